// The closed form against Ipopt's optimum of the transcribed problems (the checks 1-3)
// on a subset of the grid; examples/validate_avoid_set runs the whole grid.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/ipopt_validation.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace heliguard::reach {
namespace {

constexpr double kR = 20.0;
constexpr double kDeg = std::numbers::pi / 180.0;

// Check 1, problem (5): over a horizon T from (x0, (0, -v)) the reachable terminal positions
// form the disc of radius a T^2 / 2 about c = x0 + v0 T, so the optimum is the constant heading
// of c (eq. 6: the terminal position's direction) and l* = (|c| + a T^2 / 2)^2 - r^2. Starts 5 %
// above the boundary (l* > 0) and on it (l* = 0: compared as |x(T)| = r).
TEST(IpoptValidationTest, TerminalClearanceHeadingIsConstantAndOptimal) {
  for (double a : {2.0, 10.0, 15.0}) {
    for (double v : {50.0, 100.0}) {
      for (double lift : {1.05, 1.0}) {
        const AvoidSet set(a, kR);
        const double th = set.HeadingAtOffset(8.0, v);
        Eigen::Vector2d x0 = set.BoundaryPoint(th, v);
        x0.y() *= lift;
        const double T = set.ManeuverTime(th, v);
        const TerminalClearanceResult r = MaximizeTerminalClearance(a, kR, x0, {0.0, -v}, T);
        ASSERT_TRUE(r.report.success) << r.report.status;
        const Eigen::Vector2d c = x0 + Eigen::Vector2d(0.0, -v) * T;
        const double best = c.norm() + 0.5 * a * T * T;
        const double heading = std::atan2(c.y(), c.x());
        for (const Eigen::Vector2d& u : r.trajectory.control) {
          EXPECT_NEAR(std::atan2(u.y(), u.x()), heading, 0.5 * kDeg);
          EXPECT_NEAR(u.norm(), a, 1e-3 * a);  // full acceleration (bang)
        }
        if (lift > 1.0) {
          EXPECT_NEAR(r.clearance / (best * best - kR * kR), 1.0, 1e-3) << a << " " << v;
        } else {
          EXPECT_NEAR(r.trajectory.position.back().norm() / kR, 1.0, 1e-3) << a << " " << v;
          EXPECT_NEAR(heading, th, 1e-9);  // on the boundary, eq. 6 gives the eq. 7 heading
        }
      }
    }
  }
}

// Check 2 on the grid's corners and a middle offset: the smallest safe start equals the
// boundary within 1e-3 relative. Ipopt's answer sits slightly below (by up to ~5e-4 at
// a = 2, v = 100): the clearance is enforced at nodes and midpoints only, and the trajectory
// sags between them by about (v h / 2)^2 / (8 r).
TEST(IpoptValidationTest, MinimalManeuverDistanceMatchesTheBoundary) {
  for (double a : {2.0, 15.0}) {
    for (double v : {20.0, 100.0}) {
      for (double x0 : {0.0, 10.0, 19.8}) {
        const AvoidSet set(a, kR);
        const double y_cf = set.UpperBoundary(x0, v);
        const double T = set.ManeuverTime(set.HeadingAtOffset(x0, v), v);
        const MinimalDistanceResult r = MinimalManeuverDistance(
            a, kR, v, x0, 1.3 * T + 0.2 * std::sqrt(kR / a), 1.3 * y_cf);
        ASSERT_TRUE(r.report.success) << r.report.status << " a " << a << " v " << v << " x0 " << x0;
        EXPECT_NEAR(r.y0 / y_cf, 1.0, 1e-3) << "a " << a << " v " << v << " x0 " << x0;
      }
    }
  }
}

// Check 3: 1 % inside the boundary even Ipopt's best control comes closer than r; 1 % outside,
// the closed-form control (constant heading, full acceleration) stays clear.
TEST(IpoptValidationTest, BoundaryIsTight) {
  for (double a : {5.0, 15.0}) {
    for (double v : {50.0, 100.0}) {
      for (double x0 : {0.0, 12.0}) {
        const AvoidSet set(a, kR);
        const double y = set.UpperBoundary(x0, v);
        const double T = set.ManeuverTime(set.HeadingAtOffset(x0, v), v);
        const double horizon = 1.5 * T + 0.3 * std::sqrt(kR / a);
        const BestMinimumDistanceResult inside =
            MaximizeMinimumDistance(a, kR, {x0, 0.99 * y}, {0.0, -v}, horizon);
        ASSERT_TRUE(inside.report.success) << inside.report.status;
        EXPECT_LT(inside.min_distance, kR) << a << " " << v << " " << x0;
        const double outside =
            MinimumRangeUnderOptimalHeading(set, {{x0, 1.01 * y}, {0.0, -v}}, 2.0 * T + 1.0);
        EXPECT_GT(outside, kR) << a << " " << v << " " << x0;
      }
    }
  }
}

TEST(IpoptValidationTest, AFailedSolveIsReportedNotReturnedAsAResult) {
  TranscriptionOptions o;
  o.max_iterations = 2;
  const MinimalDistanceResult r = MinimalManeuverDistance(5.0, kR, 100.0, 0.0, 2.0, 400.0, o);
  EXPECT_FALSE(r.report.success);
  EXPECT_EQ(r.report.status, "Maximum_Iterations_Exceeded");
  EXPECT_THROW(MinimalManeuverDistance(5.0, kR, 100.0, 25.0, 2.0, 400.0), std::invalid_argument);
  EXPECT_THROW(MaximizeTerminalClearance(-1.0, kR, {0, 100}, {0, -50}, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::reach
