// The maneuver as a drag-limited point mass (PredictPass) and the heading chosen from it
// (ChooseHeading).
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/safety/maneuver_prediction.h>
#include <heliguard/safety/safety_controller.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "support/allocation_counter.h"

namespace heliguard::safety {
namespace {

// The paper's quadrotor: ct / m = 1/3 1/s, full thrust twice the weight, so the largest
// horizontal force holding altitude is sqrt(3) g (17.0 m/s^2) and the top air speed 51 m/s.
ManeuverModel PapersQuadrotor(double a_max) {
  const dynamics::QuadrotorParams quad;
  return {a_max, MaxManeuverForce(quad), quad.translational_drag / quad.mass, true, Eigen::Vector2d::Zero()};
}

// Without drag the model is the closed form's vehicle: p(t) = p + (v - v_i) t + a u t^2 / 2,
// which RK4 integrates exactly; the pass is its minimum over the horizon, found here by
// sampling every 1 ms. The segment between two 0.05 s steps is off the parabola by at most
// a dt^2 / 8 = 4 mm at 14 m/s^2, and the sampling's own error is below 1 mm: 1 cm.
TEST(ManeuverPredictionTest, WithoutDragItIsTheClosedFormsVehicle) {
  const ManeuverModel m{14.0, 1e9, 0.0, false, Eigen::Vector2d::Zero()};
  const Eigen::Vector2d p(-300.0, 40.0), v_own(10.0, -5.0), v_intruder(-30.0, 0.0);
  for (const double heading : {0.0, 1.0, 2.5, -2.0}) {
    const Eigen::Vector2d u(std::cos(heading), std::sin(heading));
    double best = p.norm(), best_t = 0.0;
    for (int i = 1; i <= 60000; ++i) {
      const double t = 1e-3 * i;
      const double r = (p + (v_own - v_intruder) * t + 0.5 * m.acceleration * t * t * u).norm();
      if (r < best) best = r, best_t = t;
    }
    const PredictedPass pass = PredictPass(m, heading, p, v_own, v_intruder);
    EXPECT_NEAR(pass.miss, best, 1e-2) << heading;
    EXPECT_NEAR(pass.time, best_t, 5e-2) << heading;
  }
}

// Drag caps the speed at max_force / k = 51 m/s: an intruder 200 m behind, overtaking along
// the maneuver's heading, catches a quadrotor that starts at rest if it is faster than that
// (52 m/s: it passes through it), and not if it is slower (50 m/s: the quadrotor is at 50 m/s
// after 11 s, when the gap has shrunk by about 140 m, and then pulls away).
TEST(ManeuverPredictionTest, DragCapsTheSpeedAtTheTopAirSpeed) {
  const ManeuverModel m = PapersQuadrotor(13.3);
  ASSERT_NEAR(m.max_force / m.drag_per_mass, 51.0, 0.1);
  const Eigen::Vector2d ahead(200.0, 0.0), rest(0.0, 0.0);
  const PredictedPass caught = PredictPass(m, 0.0, ahead, rest, {52.0, 0.0});
  EXPECT_LT(caught.miss, 1.0);
  EXPECT_GT(caught.time, 20.0);
  const PredictedPass escaped = PredictPass(m, 0.0, ahead, rest, {50.0, 0.0});
  EXPECT_GT(escaped.miss, 30.0);
  EXPECT_LT(escaped.miss, 90.0);
  // The closed form's vehicle escapes either: it has no top speed, and matches the intruder's
  // 52 m/s after 52 / a_max s, the gap then 200 - 52^2 / (2 a_max) = 98.3 m.
  const ManeuverModel closed_form{13.3, 1e9, 0.0, false, Eigen::Vector2d::Zero()};
  EXPECT_NEAR(PredictPass(closed_form, 0.0, ahead, rest, {52.0, 0.0}).miss, 200.0 - 52.0 * 52.0 / (2.0 * 13.3), 1e-2);
}

// A headwind eats the top ground speed (the drag is of the air velocity), and the learned wind
// drag in the compensation is what gives the force back below saturation: running into 10 m/s
// of headwind, the 50 m/s intruder now catches the quadrotor.
TEST(ManeuverPredictionTest, AHeadwindLowersTheTopGroundSpeed) {
  ManeuverModel m = PapersQuadrotor(13.3);
  const Eigen::Vector2d headwind(-10.0, 0.0);
  m.wind_drag = -m.drag_per_mass * headwind;  // what the waypoint controller learns
  EXPECT_LT(PredictPass(m, 0.0, {200.0, 0.0}, {0.0, 0.0}, {50.0, 0.0}).miss, 1.0);
}

// Eq. 6's heading is kept when it passes clear; in a chase the drag loses it is replaced by the
// heading of the widest predicted pass, which the prediction of that heading confirms.
TEST(ManeuverPredictionTest, EqSixsHeadingIsReplacedOnlyWhenItWouldNotPassClear) {
  const ManeuverModel m = PapersQuadrotor(13.3);
  const double target = 30.0;
  // A crossing: dodging north keeps the intruder, 500 m east and coming west, far.
  const double margin = 5.0;
  const HeadingChoice crossing = ChooseHeading(m, 0.0, target, margin, {0.0, -500.0}, {0.0, 0.0}, {0.0, -40.0});
  EXPECT_FALSE(crossing.replaced);
  EXPECT_EQ(crossing.heading, 0.0);
  EXPECT_GE(crossing.miss, target);
  EXPECT_EQ(crossing.miss, crossing.closed_form_miss);
  // A 60 m/s helicopter 400 m behind, 5 m off the track: running ahead along the track loses.
  const Eigen::Vector2d p(400.0, 5.0), v_own(25.0, 0.0), v_heli(60.0, 0.0);
  const HeadingChoice chase = ChooseHeading(m, 0.0, target, margin, p, v_own, v_heli);
  EXPECT_LT(chase.closed_form_miss, target);
  ASSERT_TRUE(chase.replaced);
  EXPECT_GT(chase.miss, 5.0 * target);
  EXPECT_EQ(chase.miss, PredictPass(m, chase.heading, p, v_own, v_heli).miss);
  EXPECT_GT(std::abs(std::remainder(chase.heading, 2.0 * std::numbers::pi)), std::numbers::pi / 6.0);  // off the track
  // Too late for any heading: a helicopter 40 m north coming south at 40 m/s, eq. 6 dodging
  // east, a little off the samples. The sample at east passes a few centimetres wider, which
  // the margin does not let replace eq. 6's heading; without the margin it would.
  const Eigen::Vector2d late(-40.0, 0.0), heli_south(-40.0, 0.0);
  const double east = 0.5 * std::numbers::pi + 0.02;
  const HeadingChoice kept = ChooseHeading(m, east, target, margin, late, {0.0, 0.0}, heli_south);
  EXPECT_LT(kept.closed_form_miss, target);
  EXPECT_FALSE(kept.replaced);
  EXPECT_EQ(kept.heading, east);
  const HeadingChoice nudged = ChooseHeading(m, east, target, 0.0, late, {0.0, 0.0}, heli_south);
  ASSERT_TRUE(nudged.replaced);
  EXPECT_LT(nudged.miss, nudged.closed_form_miss + margin);
}

// It runs at every activation, in the safety decision's path: no allocation, even when it
// sweeps every heading.
TEST(ManeuverPredictionTest, ChoosingAHeadingAllocatesNothing) {
  const ManeuverModel m = PapersQuadrotor(13.3);
  const std::size_t before = heliguard::testing::AllocationCount();
  const HeadingChoice chase = ChooseHeading(m, 0.0, 30.0, 5.0, {400.0, 5.0}, {25.0, 0.0}, {60.0, 0.0});
  EXPECT_EQ(heliguard::testing::AllocationCount(), before);
  EXPECT_TRUE(chase.replaced);  // the sweep ran
}

TEST(ManeuverPredictionTest, AnInvalidModelNamesItsField) {
  ManeuverModel m = PapersQuadrotor(13.3);
  m.Validate();
  m.drag_per_mass = -1.0;
  try {
    m.Validate();
    FAIL() << "accepted a negative drag";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drag_per_mass"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace heliguard::safety
