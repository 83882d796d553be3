// The closed-form avoid set: eq. 7 and 8 against the kinematics they come from, the inversion,
// the exact area, the queries, and the encounter-frame rotation.
#include <heliguard/reach/avoid_set.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace heliguard::reach {
namespace {

constexpr double kPi = std::numbers::pi;

struct Case {
  double a, v;
};
// Grid of the validation issue plus the braking regime (v^2 <= 2 a r at r = 20).
const Case kCases[] = {{2, 20}, {2, 50}, {5, 70}, {10, 100}, {15, 50}, {14, 98.3}, {10, 15}, {5, 5}};

// From each boundary point, full acceleration along th for T = v sin(th) / a ends exactly on the
// circle with zero radial velocity (the touch): the kinematics is polynomial, so this is exact
// up to round-off (1e-9 m on positions of ~1e3 m).
TEST(AvoidSetTest, BoundaryManeuversTouchTheCircle) {
  for (const Case& c : kCases) {
    const AvoidSet set(c.a, 20.0);
    const double th_c = set.CriticalAngle(c.v);
    for (int i = 0; i <= 50; ++i) {
      for (double th : {th_c * i / 50, kPi - th_c * i / 50}) {
        const Eigen::Vector2d p0 = set.BoundaryPoint(th, c.v);
        const double t = set.ManeuverTime(th, c.v);
        const Eigen::Vector2d u(std::cos(th), std::sin(th));
        const Eigen::Vector2d p = p0 + Eigen::Vector2d(0, -c.v) * t + 0.5 * c.a * t * t * u;
        const Eigen::Vector2d vel = Eigen::Vector2d(0, -c.v) + c.a * t * u;
        EXPECT_NEAR(p.norm(), 20.0, 1e-9) << c.a << " " << c.v << " " << th;
        EXPECT_NEAR(p.dot(vel), 0.0, 1e-7) << c.a << " " << c.v << " " << th;
      }
    }
  }
}

TEST(AvoidSetTest, WorstCaseDistanceAndCriticalAngle) {
  const AvoidSet set(5.0, 20.0);
  EXPECT_NEAR(set.Wcmmd(100.0), 100.0 * std::sqrt(2.0 * 20.0 / 5.0), 1e-9);
  EXPECT_NEAR(set.BoundaryPoint(set.CriticalAngle(100.0), 100.0).x(), 0.0, 1e-12);
  // Braking regime: v^2 = 100 <= 2 a r = 200: th_c = pi/2, head-on point r + v^2 / (2a).
  EXPECT_DOUBLE_EQ(set.CriticalAngle(10.0), kPi / 2);
  EXPECT_NEAR(set.Wcmmd(10.0), 20.0 + 100.0 / 10.0, 1e-12);
}

TEST(AvoidSetTest, HeadingAtOffsetInvertsEquationSeven) {
  for (const Case& c : kCases) {
    const AvoidSet set(c.a, 20.0);
    const double th_c = set.CriticalAngle(c.v);
    // Below the apex: the heading itself. At the apex (x = 0 up to round-off) both branches
    // meet and either heading is optimal, so compare the boundary point it gives instead.
    for (int i = 0; i < 40; ++i) {
      const double th = th_c * i / 40;
      EXPECT_NEAR(set.HeadingAtOffset(set.BoundaryPoint(th, c.v).x(), c.v), th, 1e-9)
          << c.a << " " << c.v << " " << th;
      EXPECT_NEAR(set.HeadingAtOffset(-set.BoundaryPoint(th, c.v).x(), c.v), kPi - th, 1e-9);
    }
    const Eigen::Vector2d apex = set.BoundaryPoint(th_c, c.v);
    EXPECT_LT((set.BoundaryPoint(set.HeadingAtOffset(apex.x(), c.v), c.v) - apex).norm(), 1e-9);
  }
}

// Shoelace area of a fine polygon (20000 points per branch, 20000 on the half circle): its error
// is O(n^-2) relative, ~1e-8; the closed form must agree within 1e-6.
TEST(AvoidSetTest, ClosedFormAreaMatchesAFinePolygon) {
  for (const Case& c : kCases) {
    const AvoidSet set(c.a, 20.0);
    std::vector<Eigen::Vector2d> poly;
    for (const BoundarySample& s : set.SampleBoundary(c.v, 20000)) poly.push_back(s.point);
    for (int i = 1; i < 20000; ++i) {
      const double phi = kPi + kPi * i / 20000;
      poly.emplace_back(20.0 * std::cos(phi), 20.0 * std::sin(phi));
    }
    double twice = 0.0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const Eigen::Vector2d& p = poly[i];
      const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
      twice += p.x() * q.y() - q.x() * p.y();
    }
    // The boundary runs (r,0) -> top -> (-r,0) -> bottom: counter-clockwise, positive area.
    EXPECT_NEAR(0.5 * twice / set.Area(c.v), 1.0, 1e-6) << c.a << " " << c.v;
  }
  EXPECT_NEAR(AvoidSet(5.0, 20.0).Area(0.0), kPi * 400.0, 1e-9);  // no relative motion: the disc
}

RelativeState InEncounterFrame(double x, double y, double v) {
  return {{x, y}, {0.0, -v}};
}

TEST(AvoidSetTest, ContainsAndSignedDistance) {
  const AvoidSet set(5.0, 20.0);
  const double v = 70.0;
  for (double x : {0.0, 5.0, -12.0, 19.9}) {
    const double y = set.UpperBoundary(x, v);
    EXPECT_TRUE(set.Contains(InEncounterFrame(x, y * (1 - 1e-9), v))) << x;
    EXPECT_FALSE(set.Contains(InEncounterFrame(x, y * (1 + 1e-9), v))) << x;
    EXPECT_LT(set.SignedDistance(InEncounterFrame(x, 0.99 * y, v)), 0.0);
    EXPECT_GT(set.SignedDistance(InEncounterFrame(x, 1.01 * y, v)), 0.0);
  }
  EXPECT_FALSE(set.Contains(InEncounterFrame(20.0, 10.0, v)));   // offset >= r: passes by
  EXPECT_TRUE(set.Contains(InEncounterFrame(3.0, -10.0, v)));    // inside the circle, past
  EXPECT_FALSE(set.Contains(InEncounterFrame(3.0, -30.0, v)));   // past and outside
  // Straight above the apex (a corner), and straight below the circle.
  EXPECT_NEAR(set.SignedDistance(InEncounterFrame(0.0, set.Wcmmd(v) + 10.0, v)), 10.0, 1e-6);
  EXPECT_NEAR(set.SignedDistance(InEncounterFrame(0.0, -25.0, v)), 5.0, 1e-9);
  EXPECT_NEAR(set.SignedDistance(InEncounterFrame(0.0, -15.0, v)), -5.0, 1e-9);
}

TEST(AvoidSetTest, TimeToManeuver) {
  const AvoidSet set(5.0, 20.0);
  const double v = 70.0;
  EXPECT_NEAR(set.TimeToManeuver(InEncounterFrame(8.0, set.UpperBoundary(8.0, v) + 3.0 * v, v)), 3.0,
              1e-9);
  EXPECT_LT(set.TimeToManeuver(InEncounterFrame(8.0, 10.0, v)), 0.0);
  EXPECT_EQ(set.TimeToManeuver(InEncounterFrame(25.0, 100.0, v)), INFINITY);
  EXPECT_EQ(set.TimeToManeuver(InEncounterFrame(0.0, -30.0, v)), INFINITY);
  // No relative motion: the set is the disc.
  EXPECT_EQ(set.TimeToManeuver({{5.0, 5.0}, {0.0, 0.0}}), 0.0);
  EXPECT_EQ(set.TimeToManeuver({{50.0, 5.0}, {0.0, 0.0}}), INFINITY);
  EXPECT_TRUE(set.Contains({{5.0, 5.0}, {0.0, 0.0}}));
}

// Any world orientation: the relative velocity maps to -y, and the world-frame heading, applied
// in the world, gives the touching maneuver.
TEST(AvoidSetTest, WorldFrameStatesAreRotatedAndBack) {
  const AvoidSet set(10.0, 20.0);
  const double v = 90.0;
  for (double alpha : {0.0, 0.7, 2.0, -2.9, kPi}) {
    const Eigen::Vector2d vel = v * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
    const EncounterFrame f = EncounterFrame::For(vel);
    EXPECT_LT((f.ToEncounter(vel) - Eigen::Vector2d(0, -v)).norm(), 1e-12);
    const Eigen::Vector2d p_enc = set.BoundaryPoint(0.15, v);  // th_c = 0.224 here
    const Eigen::Vector2d p_world = f.ToWorld(p_enc);
    EXPECT_LT((f.ToEncounter(p_world) - p_enc).norm(), 1e-12);
    const RelativeState s{p_world, vel};
    const double heading = set.OptimalHeading(s);
    const double t = set.ManeuverTime(0.15, v);
    const Eigen::Vector2d u(std::cos(heading), std::sin(heading));
    const Eigen::Vector2d end = p_world + vel * t + 0.5 * 10.0 * t * t * u;
    EXPECT_NEAR(end.norm(), 20.0, 1e-9) << alpha;
  }
}

// On the boundary the paper's nearest-of-120 rule agrees with the exact inversion within half a
// grid step; off the boundary it does not have to.
TEST(AvoidSetTest, NearestGridHeadingAgreesOnTheBoundary) {
  const AvoidSet set(5.0, 20.0);
  const double v = 100.0;
  const double half_step = 0.5 * set.CriticalAngle(v) / 59.0;
  for (int i = 0; i <= 200; ++i) {
    const double th = set.CriticalAngle(v) * i / 200.0;
    const RelativeState s = InEncounterFrame(set.BoundaryPoint(th, v).x(), set.BoundaryPoint(th, v).y(), v);
    const double exact = set.OptimalHeading(s), grid = set.OptimalHeadingNearest(s);
    EXPECT_NEAR(std::remainder(exact - grid, 2 * kPi), 0.0, half_step + 1e-12) << th;
  }
}

// The safety controller rounds the relative speed up before building a guarded set; that is
// conservative because the boundary rises with the speed at every lateral offset.
TEST(AvoidSetTest, BoundaryRisesWithSpeed) {
  for (double a : {2.0, 14.0}) {
    const AvoidSet set(a, 20.0);
    for (double v = 1.0; v < 120.0; v += 0.5) {
      for (double x = 0.0; x < 20.0; x += 0.5) {
        EXPECT_GE(set.UpperBoundary(x, v + 0.5), set.UpperBoundary(x, v) - 1e-9) << a << " " << v << " " << x;
      }
    }
  }
}

TEST(AvoidSetTest, BadParametersNameThemselves) {
  try {
    AvoidSet(0.0, 20.0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_acceleration = 0"), std::string::npos) << e.what();
  }
  EXPECT_THROW(AvoidSet(5.0, -1.0), std::invalid_argument);
  EXPECT_THROW(AvoidSet(5.0, 20.0).Wcmmd(-1.0), std::invalid_argument);
  EXPECT_THROW(AvoidSet(5.0, 20.0).Wcmmd(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::reach
