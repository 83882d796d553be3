// Validation of QuadrotorParams.
#include <heliguard/dynamics/quadrotor_params.h>

#include <heliguard/common/validate.h>

namespace heliguard::dynamics {

void QuadrotorParams::Validate() const {
  using common::RequireNonNegative;
  using common::RequirePositive;
  constexpr const char* kWho = "QuadrotorParams";
  RequirePositive(kWho, "mass", mass, "kg");
  RequirePositive(kWho, "inertia_x", inertia_x, "kg m^2");
  RequirePositive(kWho, "inertia_y", inertia_y, "kg m^2");
  RequirePositive(kWho, "inertia_z", inertia_z, "kg m^2");
  RequireNonNegative(kWho, "rotor_inertia", rotor_inertia, "kg m^2");
  RequirePositive(kWho, "thrust_coefficient", thrust_coefficient, "N s^2");
  RequirePositive(kWho, "torque_coefficient", torque_coefficient, "N m s^2");
  RequirePositive(kWho, "arm_length", arm_length, "m");
  RequireNonNegative(kWho, "translational_drag", translational_drag, "N s/m");
  RequireNonNegative(kWho, "rotational_drag", rotational_drag, "N m s^2");
  RequirePositive(kWho, "gravity", gravity, "m/s^2");
  RequirePositive(kWho, "max_motor_speed", max_motor_speed, "rad/s");
  if (!(MaxThrust() > HoverThrust())) {
    common::FailRange(kWho, "max_motor_speed", max_motor_speed, "rad/s",
                   "large enough that 4 kf wmax^2 exceeds the weight m g (wmax > " +
                       common::FormatNumber(MaxMotorSpeedForThrustRatio(1.0)) + " rad/s)");
  }
}

}  // namespace heliguard::dynamics
