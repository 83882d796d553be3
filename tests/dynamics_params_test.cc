// QuadrotorParams: the paper's values, the 2 m g motor limit, and errors that name the field.
#include <heliguard/dynamics/quadrotor_params.h>

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace heliguard::dynamics {
namespace {

TEST(QuadrotorParamsTest, DefaultsGiveTwiceTheWeightAtFullMotorSpeed) {
  const QuadrotorParams p;
  EXPECT_NO_THROW(p.Validate());
  EXPECT_NEAR(p.MaxThrust(), 2.0 * p.mass * p.gravity, 1e-9);
  EXPECT_NEAR(p.max_motor_speed, p.MaxMotorSpeedForThrustRatio(2.0), 1e-9);
}

struct Field {
  const char* name;
  double QuadrotorParams::*member;
  bool zero_allowed;  // drag and rotor inertia may be zero (the paper's drag-free cases)
};

class BadParamTest : public ::testing::TestWithParam<Field> {};

void ExpectRejected(const QuadrotorParams& p, const std::string& expected) {
  try {
    p.Validate();
    ADD_FAILURE() << "accepted, expected an error containing: " << expected;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be"), std::string::npos) << e.what();
  }
}

TEST_P(BadParamTest, NamesItselfInTheError) {
  const Field f = GetParam();
  QuadrotorParams p;
  p.*f.member = -1.0;
  ExpectRejected(p, std::string("QuadrotorParams.") + f.name + " = -1");
  p.*f.member = std::numeric_limits<double>::quiet_NaN();
  ExpectRejected(p, std::string("QuadrotorParams.") + f.name + " = nan");
  p.*f.member = 0.0;
  if (f.zero_allowed) {
    EXPECT_NO_THROW(p.Validate());
  } else {
    ExpectRejected(p, std::string("QuadrotorParams.") + f.name + " = 0");
  }
}

INSTANTIATE_TEST_SUITE_P(
    AllFields, BadParamTest,
    ::testing::Values(Field{"mass", &QuadrotorParams::mass, false},
                      Field{"inertia_x", &QuadrotorParams::inertia_x, false},
                      Field{"inertia_y", &QuadrotorParams::inertia_y, false},
                      Field{"inertia_z", &QuadrotorParams::inertia_z, false},
                      Field{"rotor_inertia", &QuadrotorParams::rotor_inertia, true},
                      Field{"thrust_coefficient", &QuadrotorParams::thrust_coefficient, false},
                      Field{"torque_coefficient", &QuadrotorParams::torque_coefficient, false},
                      Field{"arm_length", &QuadrotorParams::arm_length, false},
                      Field{"translational_drag", &QuadrotorParams::translational_drag, true},
                      Field{"rotational_drag", &QuadrotorParams::rotational_drag, true},
                      Field{"gravity", &QuadrotorParams::gravity, false},
                      Field{"max_motor_speed", &QuadrotorParams::max_motor_speed, false}),
    [](const ::testing::TestParamInfo<Field>& info) { return std::string(info.param.name); });

TEST(QuadrotorParamsTest, MotorLimitThatCannotLiftIsRejected) {
  QuadrotorParams p;
  p.max_motor_speed = 0.99 * p.MaxMotorSpeedForThrustRatio(1.0);
  ExpectRejected(p, "QuadrotorParams.max_motor_speed");
}

}  // namespace
}  // namespace heliguard::dynamics
