// Motor mixing (eq. 1): round trips, box limits, and the documented saturation priority.
#include <heliguard/dynamics/motor_mixer.h>

#include <gtest/gtest.h>

#include <random>

namespace heliguard::dynamics {
namespace {

class MixerTest : public ::testing::Test {
 protected:
  QuadrotorParams p_;
  MotorMixer mixer_{p_};
  double S() const { return p_.max_motor_speed * p_.max_motor_speed; }
};

// Relative round-off of the 4x4 inverse: a few ulps of the largest U component.
constexpr double kRoundTrip = 1e-12;

TEST_F(MixerTest, MixThenAllocateRecoversTheMotorSpeeds) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(0.0, p_.max_motor_speed);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector4d w{speed(rng), speed(rng), speed(rng), speed(rng)};
    const ControlInputs u = mixer_.Mix(w);
    const MotorCommand cmd = mixer_.Allocate(u);
    EXPECT_FALSE(cmd.thrust_limited || cmd.roll_pitch_limited || cmd.yaw_limited) << i;
    // Squared speeds are what the mixer is linear in; compare those.
    const Eigen::Vector4d s = w.array().square(), s_back = cmd.motor_speeds.array().square();
    EXPECT_LT((s - s_back).cwiseAbs().maxCoeff(), kRoundTrip * S()) << i;
    EXPECT_LT((mixer_.Mix(cmd.motor_speeds) - u).cwiseAbs().maxCoeff(),
              kRoundTrip * mixer_.max_thrust()) << i;
  }
}

TEST_F(MixerTest, HoverIsFourEqualMotors) {
  const MotorCommand cmd = mixer_.Allocate({p_.HoverThrust(), 0.0, 0.0, 0.0});
  const double w_hover = std::sqrt(p_.HoverThrust() / (4.0 * p_.thrust_coefficient));
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(cmd.motor_speeds[i], w_hover, 1e-9);
  EXPECT_NEAR(MotorMixer::RotorSpeedSum(cmd.motor_speeds), 0.0, 1e-9);
}

TEST_F(MixerTest, CommandsBeyondTheBoxAreClampedToEqOneLimits) {
  const MotorCommand over = mixer_.Allocate({10.0 * p_.MaxThrust(), 0.0, 0.0, 0.0});
  EXPECT_TRUE(over.thrust_limited);
  EXPECT_NEAR(over.applied[0], mixer_.max_thrust(), 1e-9);
  const MotorCommand under = mixer_.Allocate({-5.0, 0.0, 0.0, 0.0});
  EXPECT_TRUE(under.thrust_limited);
  EXPECT_EQ(under.applied[0], 0.0);
  const MotorCommand roll = mixer_.Allocate({p_.HoverThrust(), 1e3, 0.0, 0.0});
  EXPECT_TRUE(roll.roll_pitch_limited);
  EXPECT_NEAR(roll.applied[1], mixer_.max_roll_pitch(), 1e-9);
}

TEST_F(MixerTest, YawIsGivenUpBeforeRollPitchAndThrust) {
  // At hover thrust with a large roll command, the motors have little left for yaw.
  const ControlInputs want{p_.HoverThrust(), 0.8 * mixer_.max_roll_pitch(), 0.0,
                           mixer_.max_yaw()};
  const MotorCommand cmd = mixer_.Allocate(want);
  EXPECT_TRUE(cmd.yaw_limited);
  EXPECT_FALSE(cmd.thrust_limited);
  EXPECT_NEAR(cmd.applied[0], want[0], 1e-9);
  EXPECT_NEAR(cmd.applied[1], want[1], 1e-9);
  EXPECT_LT(std::abs(cmd.applied[3]), std::abs(want[3]));
  EXPECT_GT(cmd.applied[3], 0.0);  // what is left is still used, in the asked direction
}

TEST_F(MixerTest, AtFullThrustRollAndPitchAreKeptAndThrustMakesRoom) {
  const ControlInputs want{mixer_.max_thrust(), 0.5 * mixer_.max_roll_pitch(),
                           -0.3 * mixer_.max_roll_pitch(), 0.0};
  const MotorCommand cmd = mixer_.Allocate(want);
  EXPECT_TRUE(cmd.thrust_limited);
  EXPECT_NEAR(cmd.applied[1], want[1], 1e-9);
  EXPECT_NEAR(cmd.applied[2], want[2], 1e-9);
  // Thrust drops by exactly the room the two differentials need: |U2| + |U3|.
  EXPECT_NEAR(cmd.applied[0], mixer_.max_thrust() - std::abs(want[1]) - std::abs(want[2]), 1e-9);
}

TEST_F(MixerTest, MotorSpeedsStayWithinLimitsForAnyCommand) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> wild(-3.0, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const ControlInputs want{wild(rng) * mixer_.max_thrust(), wild(rng) * mixer_.max_roll_pitch(),
                             wild(rng) * mixer_.max_roll_pitch(), wild(rng) * mixer_.max_yaw()};
    const MotorCommand cmd = mixer_.Allocate(want);
    EXPECT_GE(cmd.motor_speeds.minCoeff(), 0.0);
    EXPECT_LE(cmd.motor_speeds.maxCoeff(), p_.max_motor_speed * (1.0 + 1e-15));
    EXPECT_LT((mixer_.Mix(cmd.motor_speeds) - cmd.applied).cwiseAbs().maxCoeff(),
              kRoundTrip * mixer_.max_thrust());
  }
}

}  // namespace
}  // namespace heliguard::dynamics
