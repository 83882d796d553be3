// WCERT search: the kinematic model needs none; the one-simulation search equals Algorithm 1.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/wcert/wcert.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace heliguard::wcert {
namespace {

// The closed form is exact for the relative kinematics: from the boundary the maneuver touches
// r_min (sampled every 1 ms, the minimum is within (v_t dt)^2 / (8 r) < 1e-4 m above it), so
// the kinematic WCERT is 0.
TEST(WcertTest, KinematicWcertIsZeroAndTheManeuverTouchesRmin) {
  const WcertSearch search(safety::WcertConfiguration::kKinematic);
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
  for (safety::WcertConfiguration c : {safety::WcertConfiguration::kRotationalInertia, safety::WcertConfiguration::kRotationalInertiaDrag}) {
    const WcertSearch search(c);
    const double dt = c == safety::WcertConfiguration::kRotationalInertia ? 0.02 : 0.05;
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

// From cruise: a vehicle in trim at 10 m/s (any heading against the relative velocity) flying
// the drag-compensating maneuver. Its displacement from the constant-velocity path starts at
// rest and, with the drag cancelled, grows at a after the attitude lag (the force needed,
// a + (ct/m) |v| <= 5 + 0.33 * 25 m/s^2 over 3 s, stays below the 17 m/s^2 the thrust has); the
// searches agree there too, and the kinematic vehicle is indifferent to the condition.
TEST(WcertTest, FromCruiseTheSearchesAgreeAndTheCompensatedManeuverTracksTheClosedForm) {
  const WcertSearch drag(safety::WcertConfiguration::kRotationalInertiaDrag);
  const WcertSearch kinematic(safety::WcertConfiguration::kKinematic);
  const double a = 5.0, v = 60.0;
  const double th_c = reach::AvoidSet(a, 20.0).CriticalAngle(v);
  for (double direction : {0.0, 2.0, 4.0}) {
    const WcertCondition cruise{10.0, direction, true};
    SCOPED_TRACE(direction);
    EXPECT_EQ(drag.FastSearch(a, v, th_c, 0.05, 5.0, cruise), drag.LinearSearch(a, v, th_c, 0.05, 5.0, cruise));
    EXPECT_EQ(kinematic.FastSearch(a, v, th_c, 0.05, 5.0, cruise), 0.0);
    const double heading = drag.Heading(a, v, th_c);
    const ManeuverResponse r = drag.Respond(a, heading, 3.0, cruise);
    ASSERT_EQ(r.displacement.size(), 3001u);
    EXPECT_LT(r.displacement[1].norm(), 1e-3);
    // After the lag (~0.4 s) the acceleration is a along the heading: the second difference of
    // the displacement over 1 s steps (1, 2, 3 s), off the heading by < 2 deg. Only slightly
    // less than a: the drag grows as the vehicle speeds up, and the attitude loop (given no rate
    // feed-forward) follows the rising tilt a little late, so the compensation is short by
    // (ct/m) a lag; a lag of at most 0.25 s bounds it (0.18 s measured).
    const Eigen::Vector2d late = (r.displacement[3000] - r.displacement[2000]) - (r.displacement[2000] - r.displacement[1000]);
    const double ct_m = drag.quad().translational_drag / drag.quad().mass;
    EXPECT_LE(late.norm(), a);
    EXPECT_GE(late.norm(), a * (1.0 - ct_m * 0.25));
    EXPECT_LT(std::abs(std::remainder(std::atan2(late.y(), late.x()) - heading, 2.0 * M_PI)), 2.0 * M_PI / 180.0);
  }
}

// The paper's maneuver from the same cruise does not cancel the drag: the vehicle also slows
// along its air velocity, and it needs a longer early reaction than the compensating one.
TEST(WcertTest, ThePapersManeuverFromCruiseNeedsMore) {
  const WcertSearch drag(safety::WcertConfiguration::kRotationalInertiaDrag);
  const double a = 10.0, v = 60.0, th_c = reach::AvoidSet(a, 20.0).CriticalAngle(v);
  // The air velocity along the maneuver's heading: the paper's maneuver then loses to drag
  // what the compensating one keeps.
  const double direction = drag.Heading(a, v, th_c);
  const double compensated = drag.FastSearch(a, v, th_c, 0.05, 10.0, {25.0, direction, true});
  const double plain = drag.FastSearch(a, v, th_c, 0.05, 10.0, {25.0, direction, false});
  EXPECT_GT(plain, compensated);
}

// Out of trim (WcertCondition::acceleration): a start while the vehicle brakes needs a longer
// reaction time than the flight-condition table's start in trim. At a slow closing (5 m/s, a_max
// 5 m/s^2, 16.5 m/s of air speed, the drag-compensating maneuver) braking at 8 m/s^2 against the
// air velocity needs more than a second more (1.65 s against 0.25 s), over 8 headings, at the
// apex and at the boundary's foot: the tilt must swing back through the braking's before the
// maneuver's force builds, and the velocity lost meanwhile is never made up
// (examples/wcert_out_of_trim maps it). A vanishing acceleration gives the trim's response to
// within rounding; a start the thrust cannot fly is refused.
TEST(WcertTest, AStartOutOfTrimNeedsMore) {
  const WcertSearch search(safety::WcertConfiguration::kRotationalInertiaDrag);
  const double a = 5.0, v = 5.0, airspeed = 16.5;
  const double th_c = reach::AvoidSet(a, 20.0).CriticalAngle(v);
  double trimmed = 0.0, braking = 0.0;
  for (int d = 0; d < 8; ++d) {
    const double direction = 2.0 * std::numbers::pi * d / 8;
    const WcertCondition trim{airspeed, direction, true};
    WcertCondition brake = trim;
    brake.acceleration = -8.0 * Eigen::Vector2d(std::cos(direction), std::sin(direction));
    for (double theta : {0.0, th_c}) {
      trimmed = std::max(trimmed, search.FastSearch(a, v, theta, 0.05, 20.0, trim));
      braking = std::max(braking, search.FastSearch(a, v, theta, 0.05, 20.0, brake));
    }
  }
  EXPECT_GE(braking, trimmed + 1.0) << "in trim " << trimmed << " s, braking " << braking << " s";

  // The tilt out of trim is the drag's and the acceleration's together: with a vanishing
  // acceleration, the trim's response to within rounding (3 s of it).
  WcertCondition still{airspeed, 0.3, true};
  const ManeuverResponse in_trim = search.Respond(a, 1.0, 3.0, still);
  still.acceleration = {1e-12, -1e-12};
  const ManeuverResponse nearly = search.Respond(a, 1.0, 3.0, still);
  ASSERT_EQ(in_trim.displacement.size(), nearly.displacement.size());
  for (std::size_t k = 0; k < nearly.displacement.size(); ++k) {
    ASSERT_LT((in_trim.displacement[k] - nearly.displacement[k]).norm(), 1e-9) << k;
  }
  EXPECT_GT(in_trim.displacement.back().norm(), 10.0);  // it did move: 3 s of 5 m/s^2

  WcertCondition beyond{airspeed, 0.0, true};
  beyond.acceleration = {30.0, 0.0};
  EXPECT_THROW(search.Respond(a, 1.0, 3.0, beyond), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::wcert
