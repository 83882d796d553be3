// Physical parameters of the quadrotor (paper eq. 10) and their validation.
#pragma once

#include <cmath>

namespace heliguard::dynamics {

/// Standard gravity used throughout heliguard, m/s^2 (the paper's value).
inline constexpr double kGravity = 9.81;

/// Quadrotor parameters, SI units. Defaults are the paper's eq. (10) values plus two choices
/// the paper leaves open:
/// - `rotor_inertia`: 6e-5 kg m^2, a rotor-plus-motor inertia of the size reported for
///   small quadrotors (Bouabdallah's OS4 identification, ~6e-5); it only enters through the
///   gyroscopic term, which is small at the paper's angular rates.
/// - `max_motor_speed`: chosen so that four motors at full speed give twice the weight
///   (the paper's 2 m g), i.e. wmax = sqrt(m g / (2 kf)) = 1213.05 rad/s at the defaults.
///   MaxMotorSpeedForThrustRatio() recomputes it for other masses and ratios.
struct QuadrotorParams {
  double mass = 1.5;               ///< m, kg, > 0
  double inertia_x = 5e-3;         ///< Ix, kg m^2, > 0
  double inertia_y = 5e-3;         ///< Iy, kg m^2, > 0
  double inertia_z = 8e-3;         ///< Iz, kg m^2, > 0
  double rotor_inertia = 6e-5;     ///< Ir, kg m^2, >= 0
  double thrust_coefficient = 5e-6;  ///< kf, N s^2 (thrust per motor = kf w^2), > 0
  double torque_coefficient = 1e-6;  ///< km, N m s^2 (reaction torque = km w^2), > 0
  double arm_length = 0.2;         ///< l, m, > 0
  double translational_drag = 0.5;  ///< ct, N s/m, >= 0 (0 disables drag)
  double rotational_drag = 0.1;    ///< cr, N m s^2, >= 0 (0 disables drag)
  double gravity = kGravity;       ///< g, m/s^2, > 0
  double max_motor_speed = 1213.0539971493436;  ///< wmax, rad/s, > 0

  /// Throws std::invalid_argument naming the first field out of range, its value and the
  /// valid range. Also rejects a motor limit that cannot lift the vehicle (4 kf wmax^2 <= m g).
  void Validate() const;

  /// Largest total thrust, 4 kf wmax^2, N.
  double MaxThrust() const { return 4.0 * thrust_coefficient * max_motor_speed * max_motor_speed; }
  /// Hover thrust m g, N.
  double HoverThrust() const { return mass * gravity; }
  /// Motor speed at which four motors give `ratio` times the weight, rad/s.
  double MaxMotorSpeedForThrustRatio(double ratio) const {
    return std::sqrt(ratio * mass * gravity / (4.0 * thrust_coefficient));
  }
};

}  // namespace heliguard::dynamics
