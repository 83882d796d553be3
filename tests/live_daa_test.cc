// The live service's logic on a fake clock: a head-on helicopter starts the maneuver the safety
// logic chooses and commands its force; the sets take the reaction times of the ownship's
// acceleration; the fail-safes (no ownship: alert, no command; traffic
// silent: the track goes stale and the maneuver ends) and the parameters it refuses.
#include <heliguard/live/daa.h>

#include <heliguard/safety/mode_logic.h>

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "support/adsb_report.h"

namespace heliguard::live {
namespace {

namespace mav = traffic::mavlink;

constexpr double kAltitude = 100.0;  // m above the reference, the helicopter's too (adsb_report.h)

class Recorder final : public DaaLog {
 public:
  void OnEvent(const DaaEvent& e) override { events.push_back(e); }
  int Count(DaaEvent::Kind kind) const {
    int n = 0;
    for (const DaaEvent& e : events) n += e.kind == kind;
    return n;
  }
  const DaaEvent* First(DaaEvent::Kind kind) const {
    for (const DaaEvent& e : events) {
      if (e.kind == kind) return &e;
    }
    return nullptr;
  }
  std::vector<DaaEvent> events;
};

DaaParams PapersLogic() {
  DaaParams p;
  p.safety.track.latency_mode = safety::LatencyMode::kAddToReactionTime;
  p.safety.max_latency = 0.5;
  return p;
}

// The ownship north at 20 m/s from the reference, at kAltitude, fed to the tracker as the
// autopilot's GLOBAL_POSITION_INT at 5 Hz; the helicopter 0xA00001 head-on at 40 m/s from
// 1,500 m north, reported at 2 Hz, age 0.
class HeadOn {
 public:
  static constexpr double kOwnSpeed = 20.0, kHeliSpeed = 40.0, kHeliStart = 1500.0;

  explicit HeadOn(const DaaParams& params)
      : tracker_(Params()), frame_(*Params().reference), daa_(params, tracker_, &log_) {}

  static OwnshipParams Params() {
    OwnshipParams p;
    p.reference = traffic::Geodetic{48.3537, 11.7861, 450.0};
    return p;
  }
  // Runs the clock from now_ to `until` in 20 ms ticks; fixes and reports while enabled.
  void RunTo(double until) {
    for (; now_ < until - 1e-9; now_ += 0.02) {
      const long tick = std::lround(now_ / 0.02);
      if (fixes && tick % 10 == 0) Fix();
      if (reports && tick % 25 == 0) {
        daa_.OnReport(test::Report(now_, {kHeliStart - kHeliSpeed * now_, 0.0}, {-kHeliSpeed, 0.0}));
      }
      last = daa_.Update(now_);
      if (last.acceleration_ned) last_acceleration = *last.acceleration_ned;
      if (daa_.mode() == DaaMode::kSafety && !first_safety) first_safety = now_;
    }
  }
  void Fix() {
    const double north = kOwnSpeed * now_ + 0.5 * own_acceleration * now_ * now_;
    const traffic::Geodetic g = frame_.ToGeodetic(Eigen::Vector3d(north, 0.0, -kAltitude));
    mav::GlobalPositionInt m;
    m.time_boot_ms = static_cast<std::uint32_t>(std::lround(now_ * 1e3)) + 1;
    m.lat_e7 = static_cast<std::int32_t>(std::lround(g.latitude_deg * 1e7));
    m.lon_e7 = static_cast<std::int32_t>(std::lround(g.longitude_deg * 1e7));
    m.alt_mm = static_cast<std::int32_t>(std::lround(g.height_m * 1e3));
    m.vx_cms = static_cast<std::int16_t>(std::lround((kOwnSpeed + own_acceleration * now_) * 100.0));
    ASSERT_TRUE(tracker_.OnGlobalPosition(m, now_));
  }

  DetectAndAvoid& daa() { return daa_; }
  const Recorder& log() const { return log_; }
  double now() const { return now_; }
  bool fixes = true, reports = true;
  double own_acceleration = 0.0;  ///< m/s^2 north, the ownship's (its fixes' velocity changes with it)
  DaaCommand last;
  Eigen::Vector3d last_acceleration = Eigen::Vector3d::Zero();
  std::optional<double> first_safety;

 private:
  OwnshipTracker tracker_;
  traffic::LocalNed frame_;
  Recorder log_;
  DetectAndAvoid daa_;
  double now_ = 0.0;
};

// When the maneuver starts against the head-on helicopter with `params` (a run of its own).
double FirstSafety(const DaaParams& params) {
  HeadOn probe(params);
  probe.RunTo(40.0);
  EXPECT_TRUE(probe.first_safety) << "no maneuver against a head-on helicopter";
  return probe.first_safety.value_or(0.0);
}

TEST(DetectAndAvoidTest, AHeadOnHelicopterStartsTheManeuverAndItsForceIsCommanded) {
  const DaaParams params = PapersLogic();
  HeadOn run(params);
  run.RunTo(40.0);
  ASSERT_TRUE(run.first_safety) << "no maneuver against a head-on helicopter";
  const DaaEvent* conflict = run.log().First(DaaEvent::Kind::kConflict);
  ASSERT_NE(conflict, nullptr);
  EXPECT_EQ(conflict->address, 0xA00001u);
  EXPECT_EQ(conflict->time, *run.first_safety);
  // The guard fired within one tick of the set's boundary: the range then is what the paper's
  // set reaches head-on, beyond r_min plus the closing in the reaction time and latency.
  const double closing = HeadOn::kOwnSpeed + HeadOn::kHeliSpeed;
  EXPECT_GT(conflict->range, params.safety.min_separation + closing * params.safety.EffectiveReactionTime());
  EXPECT_LT(conflict->range, HeadOn::kHeliStart - closing * 1.0);
  // The paper's maneuver: a_max along the heading chosen, the altitude held.
  EXPECT_NEAR(run.last_acceleration.head<2>().norm(), params.safety.max_acceleration, 1e-9);
  EXPECT_EQ(run.last_acceleration.z(), 0.0);
  EXPECT_NEAR(std::atan2(run.last_acceleration.y(), run.last_acceleration.x()), conflict->heading, 1e-9);
  // Head-on, eq. 6 dodges sideways (its heading within 90 deg of abeam), not straight back.
  EXPECT_GT(std::abs(std::sin(conflict->heading)), 0.5);
}

TEST(DetectAndAvoidTest, WhileAvoidingTheThreatIsHighAndTheClosestApproachIsAhead) {
  HeadOn again(PapersLogic());
  again.RunTo(FirstSafety(PapersLogic()) + 0.01);
  ASSERT_EQ(again.daa().mode(), DaaMode::kSafety);
  ASSERT_EQ(again.last.threats.size(), 1u);
  const Threat& t = again.last.threats[0];
  EXPECT_EQ(t.address, 0xA00001u);
  EXPECT_EQ(t.level, mav::ThreatLevel::kHigh);
  EXPECT_EQ(t.action, mav::CollisionAction::kMoveHorizontally);
  // Straight lines head-on: the closest approach is range / closing speed ahead, at 0 m (the
  // reports carry no noise; the ownship's fix is exact to the 1e-7 deg of the wire, 1.1 cm).
  const DaaEvent* conflict = again.log().First(DaaEvent::Kind::kConflict);
  ASSERT_NE(conflict, nullptr);
  EXPECT_NEAR(t.time_to_closest_approach, conflict->range / 60.0, 0.05);
  EXPECT_LT(t.horizontal_miss, 0.1);
  EXPECT_LT(t.vertical_miss, 0.1);
}

TEST(DetectAndAvoidTest, WithoutTheOwnshipItAlertsAndCommandsNothingThenResumes) {
  const DaaParams params = PapersLogic();
  HeadOn run(params);
  run.RunTo(FirstSafety(params) + 0.1);
  ASSERT_EQ(run.daa().mode(), DaaMode::kSafety);
  ASSERT_TRUE(run.last.acceleration_ned);
  EXPECT_FALSE(run.last.alert);
  run.fixes = false;
  // The last fix is at most 0.2 s old; it goes stale after OwnshipParams::stale_after (1 s).
  run.RunTo(run.now() + 1.0 + 0.2 + 0.04);
  EXPECT_TRUE(run.last.alert);
  EXPECT_FALSE(run.last.acceleration_ned) << "a maneuver command without knowing where the ownship is";
  EXPECT_TRUE(run.last.threats.empty());
  EXPECT_EQ(run.daa().mode(), DaaMode::kSafety) << "the mode machine is held, not reset, while blind";
  EXPECT_EQ(run.log().Count(DaaEvent::Kind::kOwnshipLost), 1);
  run.fixes = true;
  run.RunTo(run.now() + 0.1);
  EXPECT_FALSE(run.last.alert);
  EXPECT_EQ(run.log().Count(DaaEvent::Kind::kOwnshipRegained), 1);
}

TEST(DetectAndAvoidTest, BeforeTheFirstFixItAlerts) {
  HeadOn run(PapersLogic());
  run.fixes = false;
  run.RunTo(0.5);
  EXPECT_TRUE(run.last.alert);
  EXPECT_FALSE(run.last.acceleration_ned);
  EXPECT_EQ(run.log().Count(DaaEvent::Kind::kOwnshipLost), 1);
}

TEST(DetectAndAvoidTest, WhenTheTrafficFallsSilentTheTrackGoesStaleAndTheManeuverEnds) {
  DaaParams params = PapersLogic();
  // Stale after 1 s, so that the track is dropped before the (unflown) crossing clears it.
  params.safety.track.stale_after = 1.0;
  HeadOn run(params);
  run.RunTo(FirstSafety(params) + 0.1);
  ASSERT_EQ(run.daa().mode(), DaaMode::kSafety);
  run.reports = false;
  const double silent_from = run.now();
  // Dropped at the first track check (every 0.5 s) after stale_after from the last report (at
  // most 0.5 s before the silence).
  run.RunTo(silent_from + params.safety.track.stale_after + 0.5 + params.track_check_period + 0.1);
  const DaaEvent* dropped = run.log().First(DaaEvent::Kind::kTrackDropped);
  ASSERT_NE(dropped, nullptr);
  EXPECT_EQ(dropped->address, 0xA00001u);
  EXPECT_GT(dropped->time, silent_from + params.safety.track.stale_after - 0.5);
  EXPECT_LT(dropped->time, HeadOn::kHeliStart / (HeadOn::kOwnSpeed + HeadOn::kHeliSpeed));
  // Without a track the clear rule holds: the maneuver ends at once (no exit check configured).
  const DaaEvent* lost = run.log().First(DaaEvent::Kind::kTrackLost);
  ASSERT_NE(lost, nullptr);
  EXPECT_NEAR(lost->time, dropped->time, 1e-9);
  EXPECT_EQ(run.daa().mode(), DaaMode::kPosition);
  EXPECT_FALSE(run.last.acceleration_ned);
  EXPECT_EQ(run.daa().safety().track_count(), 0u);
}

TEST(DetectAndAvoidTest, WithTheCheckedExitTheManeuverEndsOnlyOnceTheReturnIsClear) {
  DaaParams params = PapersLogic();
  params.safety.checked_exit = true;
  // The waypoint 2 km north of the reference, beyond the helicopter's start: the return runs
  // back toward its path, so the exit waits until the helicopter has passed.
  const traffic::LocalNed frame(*HeadOn::Params().reference);
  params.waypoint = frame.ToGeodetic(Eigen::Vector3d(2000.0, 0.0, -kAltitude));
  HeadOn run(params);
  run.RunTo(60.0);
  const DaaEvent* conflict = run.log().First(DaaEvent::Kind::kConflict);
  const DaaEvent* clear = run.log().First(DaaEvent::Kind::kClear);
  ASSERT_NE(conflict, nullptr);
  ASSERT_NE(clear, nullptr);
  EXPECT_GT(clear->time, conflict->time);
  EXPECT_GT(clear->exit_margin, 0.0) << "ended with the return not checked clear";
  // Past the closest approach: the helicopter and the ownship have crossed (the ownship's own
  // maneuver is not flown here, so it has kept going north at 20 m/s).
  const double crossing = HeadOn::kHeliStart / (HeadOn::kOwnSpeed + HeadOn::kHeliSpeed);
  EXPECT_GT(clear->time, crossing);
  EXPECT_EQ(run.daa().mode(), DaaMode::kPosition);
}

// A table of one reaction time everywhere (a_max 5..15 m/s^2, closing 10..160 m/s, air speed
// 0..100 m/s), for maneuvers that start at `start` m/s^2 (0: in trim).
std::shared_ptr<const safety::WcertTable> FlatTable(double wcert, double start) {
  auto t = std::make_shared<safety::WcertTable>();
  t->grid = {5.0, 15.0, 5.0, 10.0, 160.0, 50.0, 0.0, 100.0, 50.0};
  t->directions = 12;
  t->wcert.assign(3 * 4 * 3, wcert);
  t->start_acceleration = start;
  return t;
}

// The sets take the reaction time of the ownship's acceleration, as the autopilot's velocities
// show it (OwnshipState::acceleration_ne) and, while maneuvering, at least the net acceleration
// commanded; before it is measured, beyond every out-of-trim table.
TEST(DetectAndAvoidTest, ASetBuiltWhileTheOwnshipAcceleratesTakesItsOutOfTrimReactionTime) {
  DaaParams params = PapersLogic();
  params.safety.wcert_table = FlatTable(0.3, 0.0);
  params.safety.out_of_trim_tables = {FlatTable(0.8, 1.0), FlatTable(1.5, 4.0)};
  // The reaction time of the helicopter's set when it is first built (it is put off while far),
  // before the maneuver.
  const auto set_reaction_time = [&](double acceleration) {
    HeadOn run(params);
    run.own_acceleration = acceleration;
    while (run.daa().safety().track_count() == 0 || run.daa().safety().guarded_set(0) == nullptr) {
      if (run.now() > 30.0) {
        ADD_FAILURE() << "no set built by 30 s";
        return 0.0;
      }
      run.RunTo(run.now() + 0.02);
    }
    EXPECT_EQ(run.daa().mode(), DaaMode::kPosition) << acceleration << " m/s^2";
    // Measured from velocities in whole cm/s, 0.005 m/s off at each end of 0.2 s or more.
    EXPECT_NEAR(run.daa().safety().own_acceleration(), acceleration, 0.05 + 1e-12);
    return run.daa().safety().guarded_set(0)->reaction_time();
  };
  const double steady = set_reaction_time(0.0);
  EXPECT_NEAR(set_reaction_time(0.5) - steady, 0.8 - 0.3, 1e-12);  // the 1 m/s^2 table
  EXPECT_NEAR(set_reaction_time(2.0) - steady, 1.5 - 0.3, 1e-12);  // the 4 m/s^2 one
  // At the first report (0 s) one fix had come, no acceleration yet: beyond every table.
  HeadOn run(params);
  run.RunTo(0.01);
  EXPECT_TRUE(std::isinf(run.daa().safety().own_acceleration()));
  // While avoiding, the net acceleration commanded counts though the (scripted) fixes show none:
  // the paper's maneuver, a_max along the heading less the drag of the ground velocity.
  // At a whole second a fix, a report and a track check come together, and the velocity the
  // track check takes is the fix's, not one carried forward with the maneuver's acceleration.
  run.RunTo(std::ceil(FirstSafety(params) + 0.5) + 0.01);
  const DaaEvent* conflict = run.log().First(DaaEvent::Kind::kConflict);
  ASSERT_NE(conflict, nullptr);
  ASSERT_EQ(run.daa().mode(), DaaMode::kSafety);
  const Eigen::Vector2d net = params.safety.max_acceleration *
                                  Eigen::Vector2d(std::cos(conflict->heading), std::sin(conflict->heading)) -
                              params.quad.translational_drag / params.quad.mass * Eigen::Vector2d(HeadOn::kOwnSpeed, 0);
  EXPECT_NEAR(run.daa().safety().own_acceleration(), net.norm(), 1e-9);
}

TEST(DetectAndAvoidTest, ParametersItCannotFlyAreNamed) {
  DaaParams p = PapersLogic();
  p.safety.track.latency_mode = safety::LatencyMode::kPropagateByAge;
  EXPECT_THROW(
      {
        try {
          p.Validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("latency_mode"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  p = PapersLogic();
  p.safety.checked_exit = true;
  try {
    p.Validate();
    ADD_FAILURE() << "checked_exit without a waypoint accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("DaaParams.waypoint"), std::string::npos) << e.what();
  }
  p = PapersLogic();
  p.track_check_period = 0.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  p = PapersLogic();
  p.gps_sigma = -1.0;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
  OwnshipTracker tracker{OwnshipParams{}};
  p = PapersLogic();
  p.safety.max_latency = -1.0;
  EXPECT_THROW(DetectAndAvoid(p, tracker, nullptr), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::live
