// The closed-loop quadrotor: attitude step response, waypoint flight, hover in wind, a step
// that neither allocates nor varies between runs, and the waypoint controller's return from a
// maneuver against its prediction (control::PredictReturn).
#include <heliguard/sim/closed_loop.h>

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "support/allocation_counter.h"

namespace heliguard::sim {
namespace {

namespace hd = heliguard::dynamics;
namespace hctl = heliguard::control;
constexpr double kDeg = std::numbers::pi / 180.0;

struct StepResponse {
  double settling_time = -1.0;  // s, last entry into the +-2 % band
  double overshoot = 0.0;       // fraction of the step
};

// Roll step of `step_rad` from hover, attitude and altitude controllers only.
StepResponse RollStep(double step_rad, double duration) {
  ClosedLoopQuadrotor sim{hd::QuadrotorParams{}};
  sim.Reset(hd::RestState({0, 0, -50}));
  hctl::AttitudeReference att;
  att.angles << step_rad, 0.0, 0.0;
  sim.HoldAttitude(att, {-50.0, 0.0, 0.0});
  StepResponse r;
  const double band = 0.02 * step_rad;
  while (sim.time() < duration) {
    sim.Step();
    const double roll = sim.state()[hd::kAttitudeIndex];
    r.overshoot = std::max(r.overshoot, (roll - step_rad) / step_rad);
    if (std::abs(roll - step_rad) > band) r.settling_time = -1.0;
    else if (r.settling_time < 0.0) r.settling_time = sim.time();
  }
  return r;
}

// Stated response (AttitudeControllerGains in sliding_mode.h): a 30 deg roll step settles into
// +-2 % within 0.8 s with under 2 % overshoot. The surface slope lambda = 6 1/s alone would give ln(50)/6 = 0.65 s;
// the rest is the reaching phase and the torque lost to rotational drag.
TEST(ClosedLoopTest, ThirtyDegreeRollStepSettlesQuickly) {
  const StepResponse r = RollStep(30.0 * kDeg, 3.0);
  RecordProperty("settling_time_s", std::to_string(r.settling_time));
  RecordProperty("overshoot", std::to_string(r.overshoot));
  std::printf("30 deg roll step: settling %.3f s, overshoot %.2f %%\n", r.settling_time,
              100.0 * r.overshoot);
  EXPECT_GT(r.settling_time, 0.0);
  EXPECT_LT(r.settling_time, 0.8);
  EXPECT_LT(r.overshoot, 0.02);
}

// Fig. 6 mission without the helicopter: from rest at the origin to (500, 500, -100) m, with
// and without the paper's wind. "Reached" = within 1 m; then it must hold within 1 m for the
// rest of a 70 s flight. 45 s is the budget: 707 m at the 28.3 m/s cruise limit is 25 s, the
// 100 m climb at 5 m/s is 20 s and overlaps, and the exponential final approach (K1 = 0.5 1/s)
// takes ~8 s from 56 m to 1 m.
class WaypointFlightTest : public ::testing::TestWithParam<double> {};

TEST_P(WaypointFlightTest, ReachesTheWaypointAndHoldsWithinOneMetre) {
  const double wind_component = GetParam();
  const Eigen::Vector3d wind{wind_component, wind_component, 0.0};
  const Eigen::Vector3d waypoint{500.0, 500.0, -100.0};
  ClosedLoopQuadrotor sim(hd::QuadrotorParams{}, {}, 1e-3, std::make_shared<hd::ConstantWind>(wind));
  sim.Reset(hd::RestState());
  sim.SetWaypoint(waypoint);
  double reached = -1.0, worst_after = 0.0, max_speed = 0.0;
  while (sim.time() < 70.0) {
    sim.Step();
    const double err = (hd::Position(sim.state()) - waypoint).norm();
    max_speed = std::max(max_speed, hd::Velocity(sim.state()).head<2>().norm());
    if (reached < 0.0 && err < 1.0) reached = sim.time();
    if (reached >= 0.0) worst_after = std::max(worst_after, err);
  }
  EXPECT_GT(reached, 0.0);
  EXPECT_LT(reached, 45.0);
  EXPECT_LT(worst_after, 1.0);
  EXPECT_LT((hd::Position(sim.state()) - waypoint).norm(), 0.01);
  // The cruise limit holds (a 2 % allowance for the velocity loop's transient).
  EXPECT_LT(max_speed, 28.3 * 1.02);
}

INSTANTIATE_TEST_SUITE_P(CalmAndPaperWind, WaypointFlightTest, ::testing::Values(0.0, -10.0));

// Hovering in the paper's wind (-10, -10, 0) m/s, the drag ct |V_wind| pushes south-west, so
// the thrust must lean north-east: nose down (pitch < 0) and right side down (roll > 0). At
// equilibrium the thrust cancels m g e3 + ct V_wind exactly, which gives the angles below; the
// integral action removes any offset, so after 40 s they match within 0.05 deg.
TEST(ClosedLoopTest, WindShiftsTheHoverAttitudeUpwind) {
  const hd::QuadrotorParams p;
  const Eigen::Vector3d wind{-10.0, -10.0, 0.0};
  ClosedLoopQuadrotor sim(p, {}, 1e-3, std::make_shared<hd::ConstantWind>(wind));
  sim.Reset(hd::RestState({0, 0, -20}));
  sim.SetWaypoint({0, 0, -20});
  sim.AdvanceTo(40.0);
  const Eigen::Vector3d thrust = -(Eigen::Vector3d(0, 0, p.mass * p.gravity) +
                                   p.translational_drag * wind);  // force the rotors must give
  const double roll = std::asin(-thrust[1] / thrust.norm());
  const double pitch = std::atan2(thrust[0], -thrust[2]);
  const hd::QuadrotorState& x = sim.state();
  EXPECT_GT(x[hd::kAttitudeIndex], 0.0);
  EXPECT_LT(x[hd::kAttitudeIndex + 1], 0.0);
  EXPECT_NEAR(x[hd::kAttitudeIndex], -roll, 0.05 * kDeg);
  EXPECT_NEAR(x[hd::kAttitudeIndex + 1], -pitch, 0.05 * kDeg);
  EXPECT_LT(hd::Position(x).head<2>().norm(), 0.01);
}

TEST(ClosedLoopTest, StepDoesNotAllocate) {
  ClosedLoopQuadrotor sim(hd::QuadrotorParams{}, {}, 1e-3,
                          std::make_shared<hd::ConstantWind>(Eigen::Vector3d(-10, -10, 0)));
  sim.Reset(hd::RestState());
  sim.SetWaypoint({500, 500, -100});
  sim.Step();
  const std::size_t before = heliguard::testing::AllocationCount();
  for (int i = 0; i < 5000; ++i) sim.Step();
  EXPECT_EQ(heliguard::testing::AllocationCount(), before);
}

// Catches reads of uninitialised or stale state between runs (and, later, any hidden global
// state); bit-for-bit equality is the promise, so no tolerance.
TEST(ClosedLoopTest, SameInputsSameBits) {
  auto fly = [] {
    ClosedLoopQuadrotor sim(hd::QuadrotorParams{}, {}, 1e-3,
                            std::make_shared<hd::ConstantWind>(Eigen::Vector3d(-10, -10, 0)));
    sim.Reset(hd::RestState());
    sim.SetWaypoint({500, 500, -100});
    sim.AdvanceTo(10.0);
    return sim.state();
  };
  EXPECT_EQ(fly(), fly());
}

TEST(ClosedLoopTest, StepThatDoesNotDivideTheControllerPeriodIsRejected) {
  try {
    ClosedLoopQuadrotor sim(hd::QuadrotorParams{}, {}, 0.0015);
    FAIL() << "accepted a 1.5 ms step against a 2 ms controller period";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("ClosedLoopQuadrotor.step"), std::string::npos);
  }
  EXPECT_THROW(ClosedLoopQuadrotor(hd::QuadrotorParams{}, {}, -1e-3), std::invalid_argument);
}

// The waypoint controller's return from a maneuver, as the exit check predicts it
// (control::PredictReturn on a point mass), against the 6-DOF closed loop: from cruise north at
// 28.3 m/s, a_max 14 m/s^2 held for 1-5 s along headings from ahead to behind (faster than
// cruise, braking, reversing, sideways), then the waypoint controller takes over toward a
// waypoint 3 km north. The largest position error over the 15 s after the take-over (2.8 m
// measured, behind the 5 m maneuver's reversal) is what SafetyParams::return_margin must
// hold: 3.5 m here. At the sample the model calls settled (its speed within 0.5 m/s of the
// reference) the real vehicle is within 1.8 m/s of its cruise (the model's timing is off by a
// fraction of a second); 2.5 m/s here.
TEST(ClosedLoopTest, TheReturnIsWhatPredictReturnSays) {
  const hd::QuadrotorParams quad;
  const hctl::FlightControllerParams control;
  const Eigen::Vector3d waypoint(3000.0, 0.0, -50.0);
  double worst = 0.0, worst_settled_speed = 0.0;
  for (const double heading_deg : {0.0, 45.0, 90.0, 135.0, 180.0, -120.0}) {
    for (const double duration : {1.0, 2.5, 5.0}) {
      ClosedLoopQuadrotor sim{quad, control};
      sim.Reset(hd::RestState({0, 0, -50}));
      sim.SetWaypoint(waypoint);
      sim.AdvanceTo(20.0);  // in cruise
      const double h = heading_deg * kDeg, a = 14.0, g = quad.gravity;
      const double ax = a * std::cos(h), ay = a * std::sin(h);  // yaw 0
      hctl::AttitudeReference att;
      const double theta = std::atan2(-ax, g);
      att.angles << std::atan2(ay * std::cos(theta), g), theta, 0.0;
      sim.HoldAttitude(att, {-50.0, 0.0, 0.0});
      sim.AdvanceTo(20.0 + duration);
      const hd::QuadrotorState x = sim.state();
      hctl::PredictedReturn predicted;
      hctl::PredictReturn(quad, control.position, x.segment<2>(hd::kPositionIndex), x.segment<2>(hd::kVelocityIndex),
                          hctl::HorizontalSpecificForce(x, g), waypoint.head<2>(), Eigen::Vector2d::Zero(), {},
                          predicted);
      ASSERT_GT(predicted.count, 100);
      ASSERT_LT(predicted.settled, predicted.count) << heading_deg << " deg, " << duration << " s";
      const double t0 = sim.time();
      sim.SetWaypoint(waypoint);
      double error = 0.0;
      for (int k = 0; k < predicted.count; ++k) {
        const hctl::ReturnSample& s = predicted.samples[static_cast<std::size_t>(k)];
        sim.AdvanceTo(t0 + s.time);
        error = std::max(error, (sim.state().segment<2>(hd::kPositionIndex) - s.position).norm());
        if (k == predicted.settled) {
          const Eigen::Vector2d v = sim.state().segment<2>(hd::kVelocityIndex);
          worst_settled_speed = std::max(worst_settled_speed, (v - Eigen::Vector2d(28.3, 0.0)).norm());
        }
      }
      std::printf("maneuver %6.1f deg for %.1f s: return predicted within %.2f m, settled after %.1f s\n",
                  heading_deg, duration, error, predicted.samples[static_cast<std::size_t>(predicted.settled)].time);
      worst = std::max(worst, error);
    }
  }
  RecordProperty("worst_error_m", std::to_string(worst));
  RecordProperty("worst_settled_speed_error_mps", std::to_string(worst_settled_speed));
  EXPECT_LT(worst, 3.5);
  EXPECT_LT(worst_settled_speed, 2.5);
}

}  // namespace
}  // namespace heliguard::sim
