// WCERT search: the kinematic model needs none; the one-simulation search equals Algorithm 1.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/safety/wcert.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::safety {
namespace {

// The closed form is exact for the relative kinematics: from the boundary the maneuver touches
// r_min (sampled every 1 ms, the minimum is within (v_t dt)^2 / (8 r) < 1e-4 m above it), so
// the kinematic WCERT is 0.
TEST(WcertTest, KinematicWcertIsZeroAndTheManeuverTouchesRmin) {
  const WcertSearch search(WcertConfiguration::kKinematic);
  for (double a : {5.0, 10.0, 15.0}) {
    for (double v : {50.0, 100.0}) {
      const double th_c = reach::AvoidSet(a, 20.0).CriticalAngle(v);
      for (double theta : {th_c, 0.5 * th_c}) {
        EXPECT_NEAR(search.WorstCase(a, v, theta, 0.0), 20.0, 1e-4) << a << " " << v << " " << theta;
      }
      EXPECT_EQ(search.FastSearch(a, v, th_c, 0.02), 0.0);
    }
  }
}

// Algorithm 1 (a fresh 6-DOF simulation per candidate) against the one-simulation search, on a
// coarse table of the RI and RI + drag configurations: the same grid value in every cell.
TEST(WcertTest, FastSearchEqualsAlgorithmOneOnACoarseGrid) {
  for (WcertConfiguration c : {WcertConfiguration::kRotationalInertia, WcertConfiguration::kRotationalInertiaDrag}) {
    const WcertSearch search(c);
    const double dt = c == WcertConfiguration::kRotationalInertia ? 0.02 : 0.05;
    for (double a : {5.0, 15.0}) {
      for (double v : {50.0, 100.0}) {
        const double th_c = reach::AvoidSet(a, 20.0).CriticalAngle(v);
        const double linear = search.LinearSearch(a, v, th_c, dt);
        const double fast = search.FastSearch(a, v, th_c, dt);
        EXPECT_EQ(linear, fast) << "a " << a << " v " << v;
        EXPECT_GT(fast, 0.0);  // the 6-DOF vehicle needs some early reaction
        // And it is enough, while one step less is not.
        EXPECT_GE(search.WorstCase(a, v, th_c, fast), 20.0 * (1.0 - 1e-9));
        EXPECT_LT(search.WorstCase(a, v, th_c, fast - dt), 20.0);
      }
    }
  }
}

}  // namespace
}  // namespace heliguard::safety
