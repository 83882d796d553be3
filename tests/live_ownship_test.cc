// The ownship from the autopilot's messages: the frame's origin, positions and velocities in it,
// which velocity wins, staleness (the fail-safe's input), repeats and out-of-range fixes refused.
#include <heliguard/live/ownship.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace heliguard::live {
namespace {

namespace mav = traffic::mavlink;

mav::GlobalPositionInt Fix(std::uint32_t boot_ms, std::int32_t lat_e7, std::int32_t lon_e7, std::int32_t alt_mm) {
  mav::GlobalPositionInt g;
  g.time_boot_ms = boot_ms;
  g.lat_e7 = lat_e7;
  g.lon_e7 = lon_e7;
  g.alt_mm = alt_mm;
  g.vx_cms = 2000;
  g.vy_cms = -500;
  g.vz_cms = 10;
  return g;
}

TEST(OwnshipTrackerTest, TheFirstFixIsTheOriginAndLaterOnesLieInItsFrame) {
  OwnshipTracker t{OwnshipParams{}};
  EXPECT_FALSE(t.At(0.0));
  EXPECT_FALSE(t.frame());
  ASSERT_TRUE(t.OnGlobalPosition(Fix(1000, 483537000, 117861000, 550000), 10.0));
  ASSERT_TRUE(t.frame());
  EXPECT_DOUBLE_EQ(t.frame()->reference().latitude_deg, 48.3537);
  std::optional<OwnshipState> s = t.At(10.2);
  ASSERT_TRUE(s);
  EXPECT_LT(s->position_ned.norm(), 1e-6);
  EXPECT_EQ(s->fix_time, 10.0);
  EXPECT_EQ(s->velocity_ned, Eigen::Vector3d(20.0, -5.0, 0.1));
  EXPECT_FALSE(s->attitude);
  // 0.001 deg north and 100 m higher: the meridian's radius of curvature at 48.354 deg is
  // 6,371.131 km, 550 m above it 1e-3 deg of arc is 111.207 m (the chord differs by micrometres).
  ASSERT_TRUE(t.OnGlobalPosition(Fix(1100, 483547000, 117861000, 650000), 10.5));
  s = t.At(10.5);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->position_ned.x(), 111.207, 0.002);
  EXPECT_NEAR(s->position_ned.y(), 0.0, 1e-6);
  EXPECT_NEAR(s->position_ned.z(), -100.0, 0.01);
  EXPECT_EQ(t.fixes(), 2);
}

TEST(OwnshipTrackerTest, AConfiguredReferenceIsTheOrigin) {
  OwnshipParams p;
  p.reference = traffic::Geodetic{48.3537, 11.7861, 450.0};
  OwnshipTracker t{p};
  ASSERT_TRUE(t.frame());
  ASSERT_TRUE(t.OnGlobalPosition(Fix(1, 483537000, 117861000, 550000), 0.0));
  EXPECT_NEAR(t.At(0.0)->position_ned.z(), -100.0, 1e-6);
}

TEST(OwnshipTrackerTest, AFreshLocalVelocityIsPreferredAndAStaleOneIsNot) {
  OwnshipTracker t{OwnshipParams{}};
  mav::LocalPositionNed l;
  l.vx = 19.875F;
  l.vy = -5.125F;
  l.vz = 0.25F;
  t.OnLocalPosition(l, 0.0);
  ASSERT_TRUE(t.OnGlobalPosition(Fix(1, 483537000, 117861000, 550000), 0.3));
  EXPECT_EQ(t.At(0.3)->velocity_ned, Eigen::Vector3d(19.875, -5.125, 0.25));
  // 0.6 s later the local velocity is older than velocity_fresh_for (0.5 s): the fix's own is used.
  ASSERT_TRUE(t.OnGlobalPosition(Fix(2, 483537000, 117861000, 550000), 0.6));
  EXPECT_EQ(t.At(0.6)->velocity_ned, Eigen::Vector3d(20.0, -5.0, 0.1));
  // A new local velocity replaces the velocity of the current fix at once.
  l.vx = 1.0F;
  t.OnLocalPosition(l, 0.7);
  EXPECT_EQ(t.At(0.7)->velocity_ned.x(), 1.0);
}

TEST(OwnshipTrackerTest, WithoutAFixForStaleAfterTheOwnshipIsUnknown) {
  OwnshipParams p;
  p.stale_after = 1.0;
  OwnshipTracker t{p};
  ASSERT_TRUE(t.OnGlobalPosition(Fix(1, 483537000, 117861000, 550000), 5.0));
  mav::Attitude a;
  a.roll = 0.25F;
  a.yaw = -1.5F;
  t.OnAttitude(a, 5.2);
  EXPECT_TRUE(t.At(6.0));
  EXPECT_EQ(*t.At(6.0)->attitude, Eigen::Vector3d(0.25, 0.0, -1.5));
  EXPECT_FALSE(t.At(6.001));  // the fix is older than stale_after
  EXPECT_FALSE(t.At(4.9));    // the clock before the fix: nothing is known
  // An attitude older than stale_after is left out, the fix still given.
  ASSERT_TRUE(t.OnGlobalPosition(Fix(2, 483537000, 117861000, 550000), 6.5));
  ASSERT_TRUE(t.At(6.5));
  EXPECT_FALSE(t.At(6.5)->attitude);
}

TEST(OwnshipTrackerTest, RepeatsAndPositionsOutOfRangeAreNotTaken) {
  OwnshipTracker t{OwnshipParams{}};
  ASSERT_TRUE(t.OnGlobalPosition(Fix(500, 483537000, 117861000, 550000), 1.0));
  EXPECT_FALSE(t.OnGlobalPosition(Fix(500, 483547000, 117861000, 550000), 1.1));  // the same time_boot_ms
  EXPECT_EQ(t.At(1.1)->fix_time, 1.0);
  EXPECT_TRUE(t.OnGlobalPosition(Fix(20, 483537000, 117861000, 550000), 1.2));  // the autopilot restarted
  EXPECT_FALSE(t.OnGlobalPosition(Fix(30, 483537000, 117861000, 200000000), 1.3));  // 200 km up
  EXPECT_EQ(t.fixes(), 2);

  traffic::TrafficRecord r;
  r.ownship = true;
  r.latitude_deg = 48.3537;
  r.longitude_deg = 11.7861;
  EXPECT_FALSE(t.OnOwnshipReport(r, 2.0));  // no altitude
  r.altitude_m = 560.0;
  r.ground_speed_mps = 10.0;
  r.track_deg = 90.0;
  r.vertical_rate_mps = 1.0;
  ASSERT_TRUE(t.OnOwnshipReport(r, 2.0));
  const Eigen::Vector3d v = t.At(2.0)->velocity_ned;
  EXPECT_NEAR(v.x(), 0.0, 1e-12);
  EXPECT_NEAR(v.y(), 10.0, 1e-12);
  EXPECT_EQ(v.z(), -1.0);
}

TEST(OwnshipTrackerTest, TheAutopilotsWindAndAFasterVelocityComeWithTheirTimes) {
  OwnshipTracker t{OwnshipParams{}};
  ASSERT_TRUE(t.OnGlobalPosition(Fix(1000, 483537000, 117861000, 550000), 10.0));
  EXPECT_EQ(t.At(10.0)->velocity_time, 10.0);
  EXPECT_FALSE(t.At(10.0)->wind_ne);
  mav::WindCov w;
  w.wind_x = -10.0F;
  w.wind_y = -5.0F;
  t.OnWind(w, 10.1);
  ASSERT_TRUE(t.At(10.2)->wind_ne);
  EXPECT_EQ(*t.At(10.2)->wind_ne, Eigen::Vector2d(-10.0, -5.0));
  // A LOCAL_POSITION_NED between fixes brings its velocity, at its own time.
  mav::LocalPositionNed l;
  l.vx = 21.0F;
  t.OnLocalPosition(l, 10.3);
  EXPECT_EQ(t.At(10.3)->velocity_ned.x(), 21.0);
  EXPECT_EQ(t.At(10.3)->velocity_time, 10.3);
  EXPECT_EQ(t.At(10.3)->fix_time, 10.0);
  // The wind is forgotten after wind_fresh_for (5 s), while fixes go on.
  ASSERT_TRUE(t.OnGlobalPosition(Fix(7000, 483537000, 117861000, 550000), 15.2));
  EXPECT_FALSE(t.At(15.2)->wind_ne);
}

TEST(OwnshipTrackerTest, TheAccelerationIsTheVelocitysChangeOverTheWindow) {
  OwnshipTracker t{OwnshipParams{}};  // acceleration_window 0.2 s, stale_after 1 s
  mav::GlobalPositionInt g = Fix(1, 483537000, 117861000, 550000);
  g.vx_cms = 1000;
  ASSERT_TRUE(t.OnGlobalPosition(g, 0.0));  // (10, -5) m/s at 0
  EXPECT_FALSE(t.At(0.0)->acceleration_ne);
  // LOCAL_POSITION_NED every 1/32 s (exact in binary) of a braking north and a turn east:
  // v = (10 - 2 t, -5 + t) m/s, 2.24 m/s^2.
  mav::LocalPositionNed l;
  const auto local = [&](int k) {
    const double at = k / 32.0;
    l.vx = static_cast<float>(10.0 - 2.0 * at);
    l.vy = static_cast<float>(-5.0 + at);
    t.OnLocalPosition(l, at);
    return at;
  };
  for (int k = 1; k <= 6; ++k) local(k);
  EXPECT_FALSE(t.At(local(6))->acceleration_ne) << "0.19 s: not yet a window apart";
  // At 7/32 s the difference from the fix's velocity, over 0.22 s; float velocities are
  // within 1e-6 m/s, 5e-6 m/s^2 after the division.
  std::optional<Eigen::Vector2d> a = t.At(local(7))->acceleration_ne;
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->x(), -2.0, 1e-5);
  EXPECT_NEAR(a->y(), 1.0, 1e-5);
  // The next one differences from 7/32 s on: at 8/32 s it is the same as at 7/32 s.
  EXPECT_EQ(t.At(local(8))->acceleration_ne, a);
  for (int k = 9; k <= 14; ++k) local(k);
  a = t.At(local(14))->acceleration_ne;
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->x(), -2.0, 1e-5);
  // A gap of more than stale_after between samples: nothing to difference from, until the
  // next sample a window later.
  g.time_boot_ms = 2;
  ASSERT_TRUE(t.OnGlobalPosition(g, 2.0));
  EXPECT_FALSE(t.At(2.0)->acceleration_ne);
  g.time_boot_ms = 3;
  g.vy_cms = -400;
  ASSERT_TRUE(t.OnGlobalPosition(g, 2.25));
  a = t.At(2.25)->acceleration_ne;
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->x(), 0.0, 1e-12);
  EXPECT_NEAR(a->y(), 4.0, 1e-12);
}

TEST(OwnshipTrackerTest, BadParametersAreNamed) {
  // `p` is refused with an error that names `field`.
  const auto expect_named = [](const OwnshipParams& p, const std::string& field) {
    try {
      OwnshipTracker t{p};
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  OwnshipParams p;
  p.stale_after = 0.0;
  EXPECT_THROW(OwnshipTracker{p}, std::invalid_argument);
  p = {};
  p.velocity_fresh_for = std::numeric_limits<double>::quiet_NaN();
  expect_named(p, "velocity_fresh_for");
  p = {};
  p.acceleration_window = 0.0;
  expect_named(p, "acceleration_window");
  p = {};
  p.reference = traffic::Geodetic{91.0, 0.0, 0.0};
  EXPECT_THROW(OwnshipTracker{p}, std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::live
