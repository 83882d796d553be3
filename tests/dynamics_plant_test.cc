// The 6-DOF plant (eq. 2): hover equilibrium, thrust direction, drag, terminal speed.
#include <heliguard/automaton/rk4.h>
#include <heliguard/dynamics/quadrotor_plant.h>
#include <heliguard/dynamics/sin_cos.h>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

namespace heliguard::dynamics {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

class PlantTest : public ::testing::Test {
 protected:
  QuadrotorParams p_;
  QuadrotorPlant plant_{p_};
  MotorMixer mixer_{p_};

  PlantInput Input(const ControlInputs& u, const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
    return plant_.InputFromMotors(mixer_.Allocate(u).motor_speeds, wind);
  }
};

TEST_F(PlantTest, HoverIsAnEquilibrium) {
  // Anywhere, at any yaw: level, at rest, four equal motors giving m g.
  for (double yaw : {0.0, 1.0, -2.5}) {
    const QuadrotorState x = RestState({12.0, -40.0, -100.0}, yaw);
    QuadrotorState xdot;
    plant_.Derivative(x, Input({p_.HoverThrust(), 0, 0, 0}), xdot);
    EXPECT_LT(xdot.cwiseAbs().maxCoeff(), 1e-12) << "yaw " << yaw << "\n" << xdot.transpose();
  }
}

TEST_F(PlantTest, ThrustPointsAlongBodyMinusZ) {
  QuadrotorState xdot;
  // Nose down (negative pitch) accelerates north, right side down (positive roll) east.
  QuadrotorState x = RestState();
  Attitude(x) << 0.0, -30.0 * kDeg, 0.0;
  plant_.Derivative(x, Input({p_.HoverThrust(), 0, 0, 0}), xdot);
  EXPECT_NEAR(xdot[kVelocityIndex], p_.gravity * std::sin(30.0 * kDeg), 1e-12);
  EXPECT_NEAR(xdot[kVelocityIndex + 1], 0.0, 1e-12);
  Attitude(x) << 30.0 * kDeg, 0.0, 0.0;
  plant_.Derivative(x, Input({p_.HoverThrust(), 0, 0, 0}), xdot);
  EXPECT_NEAR(xdot[kVelocityIndex + 1], p_.gravity * std::sin(30.0 * kDeg), 1e-12);
  // The plant's thrust direction is the third column of R_BW.
  Attitude(x) << 0.3, -0.2, 1.1;
  plant_.Derivative(x, Input({p_.HoverThrust(), 0, 0, 0}), xdot);
  const Eigen::Vector3d expected =
      Eigen::Vector3d(0, 0, p_.gravity) -
      p_.HoverThrust() / p_.mass * RotationBodyToWorld(Attitude(x)).col(2);
  EXPECT_LT((xdot.segment<3>(kVelocityIndex) - expected).norm(), 1e-12);
}

TEST_F(PlantTest, PositiveDifferentialThrustRollsAndPitchesPositively) {
  QuadrotorState xdot;
  plant_.Derivative(RestState(), Input({p_.HoverThrust(), 1.0, 0.5, 0.01}), xdot);
  EXPECT_NEAR(xdot[kBodyRateIndex], 1.0 * p_.arm_length / p_.inertia_x, 1e-9);
  EXPECT_NEAR(xdot[kBodyRateIndex + 1], 0.5 * p_.arm_length / p_.inertia_y, 1e-9);
  EXPECT_NEAR(xdot[kBodyRateIndex + 2], 0.01 / p_.inertia_z, 1e-9);
}

TEST_F(PlantTest, RotationalDragOpposesTheRateWithItsSign) {
  QuadrotorState x = RestState(), xdot;
  for (double rate : {2.0, -2.0}) {
    BodyRates(x) << rate, 0.0, 0.0;
    plant_.Derivative(x, Input({p_.HoverThrust(), 0, 0, 0}), xdot);
    EXPECT_NEAR(xdot[kBodyRateIndex], -p_.rotational_drag * rate * std::abs(rate) / p_.inertia_x,
                1e-9);
  }
}

TEST_F(PlantTest, WindDragPushesAHoveringVehicleDownwind) {
  const Eigen::Vector3d wind{-10.0, -10.0, 0.0};
  QuadrotorState xdot;
  plant_.Derivative(RestState(), Input({p_.HoverThrust(), 0, 0, 0}, wind), xdot);
  const Eigen::Vector3d expected = p_.translational_drag / p_.mass * wind;
  EXPECT_LT((xdot.segment<3>(kVelocityIndex) - expected).norm(), 1e-12);
}

// Paper, section V: a horizontal thrust of sqrt(3) m g against ct gives v = sqrt(3) m g / ct
// = 50.97 m/s. Full thrust 2 m g at 60 deg nose-down holds altitude (2 m g cos 60 = m g) and
// pushes sqrt(3) m g forward. With no torque the attitude stays put. After 60 s (20 time
// constants m / ct = 3 s) the residual is 51 e^-20 ~ 1e-7 m/s; RK4 at 10 ms on this linear
// velocity equation is accurate to ~1e-9. Tolerance 1e-4 m/s.
TEST_F(PlantTest, TerminalSpeedUnderSqrtThreeWeightIsAbout51) {
  QuadrotorState x = RestState();
  Attitude(x) << 0.0, -60.0 * kDeg, 0.0;
  const Eigen::Vector4d full = Eigen::Vector4d::Constant(p_.max_motor_speed);
  const PlantInput in = plant_.InputFromMotors(full, Eigen::Vector3d::Zero());
  automaton::Rk4<QuadrotorState> rk4;
  auto f = [&](double, const QuadrotorState& s, QuadrotorState& d) { plant_.Derivative(s, in, d); };
  const double h = 0.01;
  for (int i = 0; i < 6000; ++i) rk4.Step(f, i * h, h, x);
  const double expected = std::sqrt(3.0) * p_.mass * p_.gravity / p_.translational_drag;
  EXPECT_NEAR(expected, 50.97, 0.01);
  EXPECT_NEAR(x[kVelocityIndex], expected, 1e-4);
  EXPECT_NEAR(x[kVelocityIndex + 1], 0.0, 1e-9);
  EXPECT_NEAR(x[kVelocityIndex + 2], 0.0, 1e-9);
  EXPECT_NEAR(x[kAttitudeIndex + 1], -60.0 * kDeg, 1e-12);
}

TEST_F(PlantTest, RotationMatrixIsOrthonormalZyx) {
  const Eigen::Matrix3d r = RotationBodyToWorld({0.3, -0.7, 2.0});
  EXPECT_LT((r.transpose() * r - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
  const Eigen::Matrix3d zyx = (Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(-0.7, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
  EXPECT_LT((r - zyx).norm(), 1e-14);
}

TEST(SinCosTest, AgreesWithLibmToAFewUnitsInTheLastPlace) {
  // Each value is a table node (libm's, within half an ulp) times a series term plus another
  // such product: three roundings of numbers at most 1 in size, 3 x 2^-53 ~ 3.3e-16, and libm's
  // own half ulp on top. A wrong series coefficient or a node off by one shows as 1e-9 or more.
  double worst = 0.0;
  const double step = 1e-6 * std::numbers::sqrt2;  // no relation to the 1/64 rad nodes
  for (double a = -8.5; a <= 8.5; a += step) {
    const SinCos sc = SinCosOf(a);
    worst = std::max({worst, std::abs(sc.sin - std::sin(a)), std::abs(sc.cos - std::cos(a))});
  }
  // The edges of each node's interval, where the remainder is largest (|d| = 1/128).
  for (int k = -512; k <= 512; ++k) {
    for (const double a : {(k + 0.5) / 64.0, std::nextafter((k + 0.5) / 64.0, 0.0), k / 64.0}) {
      const SinCos sc = SinCosOf(a);
      worst = std::max({worst, std::abs(sc.sin - std::sin(a)), std::abs(sc.cos - std::cos(a))});
    }
  }
  EXPECT_LT(worst, 4.5e-16);
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst_absolute_difference", text);
}

TEST(SinCosTest, OutsideTheTableItIsLibmAndNothingBreaks) {
  for (const double a : {8.0001, -9.5, 1e6, -1e300}) {
    EXPECT_EQ(SinCosOf(a).sin, std::sin(a));
    EXPECT_EQ(SinCosOf(a).cos, std::cos(a));
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(std::isnan(SinCosOf(nan).sin) && std::isnan(SinCosOf(nan).cos));
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(SinCosOf(inf).sin) && std::isnan(SinCosOf(-inf).cos));
  // Signs and exact values where they are known: 0, and the table's own nodes.
  EXPECT_EQ(SinCosOf(0.0).sin, 0.0);
  EXPECT_EQ(SinCosOf(0.0).cos, 1.0);
  EXPECT_EQ(SinCosOf(-0.5).sin, std::sin(-0.5));
  EXPECT_EQ(SinCosOf(1.0).cos, std::cos(1.0));
}

}  // namespace
}  // namespace heliguard::dynamics
