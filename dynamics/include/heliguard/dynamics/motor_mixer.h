// Motor mixing of paper eq. (1) and its inverse with saturation to the motor limits.
#pragma once

#include <heliguard/dynamics/quadrotor_params.h>

#include <Eigen/Core>

namespace heliguard::dynamics {

/// The four control inputs of eq. (1): U1 total thrust (N), U2 and U3 roll and pitch
/// differential thrusts (N; the torques are U2 l and U3 l), U4 yaw torque (N m).
using ControlInputs = Eigen::Vector4d;

/// Result of allocating a desired ControlInputs to the motors.
struct MotorCommand {
  Eigen::Vector4d motor_speeds = Eigen::Vector4d::Zero();  ///< w1..w4, rad/s, in [0, wmax]
  ControlInputs applied = ControlInputs::Zero();  ///< U actually produced by motor_speeds
  bool thrust_limited = false;  ///< U1 was moved to make room (or clamped to its range)
  bool roll_pitch_limited = false;  ///< U2 or U3 was clamped to +-kf wmax^2
  bool yaw_limited = false;     ///< U4 was reduced
};

/// Eq. (1): U = M [w1^2 .. w4^2] with rows [kf kf kf kf], [0 kf 0 -kf], [kf 0 -kf 0],
/// [km -km km -km]. Motor 1 is at the front (+x body), 2 on the left (-y), 3 at the back,
/// 4 on the right; positive U2 rolls right-side-down, positive U3 pitches nose-up, motors 1
/// and 3 turn the same way (Omega = -w1 + w2 - w3 + w4).
///
/// Allocate() resolves an infeasible command in this order of priority:
///   1. every input is first clamped to its eq. (1) box (0 <= U1 <= 4 kf wmax^2,
///      |U2|, |U3| <= kf wmax^2, |U4| <= 2 km wmax^2);
///   2. roll and pitch (U2, U3) are kept exactly;
///   3. yaw U4 is reduced to what the motors have left at the commanded thrust;
///   4. only if no yaw at all makes room, thrust U1 moves to the nearest value that does (by
///      |U2| + |U3| at most; at full thrust the quadrotor would otherwise have no roll or
///      pitch authority), and U4 takes the one value left there.
/// A command the motors can produce is returned unchanged.
/// This keeps the thrust direction, the quantity the position and safety controllers rely on.
class MotorMixer {
 public:
  /// Throws std::invalid_argument if `params` is invalid.
  explicit MotorMixer(const QuadrotorParams& params);

  /// U from motor speeds (rad/s), eq. (1).
  ControlInputs Mix(const Eigen::Vector4d& motor_speeds) const;

  /// Motor speeds that realise `desired` as closely as the priority above allows.
  /// Allocation-free. Throws std::invalid_argument if a component of `desired` is not finite.
  MotorCommand Allocate(const ControlInputs& desired) const;

  /// Omega = -w1 + w2 - w3 + w4 (rad/s), the rotor-speed sum of the gyroscopic term.
  static double RotorSpeedSum(const Eigen::Vector4d& motor_speeds) {
    return -motor_speeds[0] + motor_speeds[1] - motor_speeds[2] + motor_speeds[3];
  }

  /// Box limits of eq. (1).
  double max_thrust() const { return 4.0 * kf_ * w2max_; }       ///< N
  double max_roll_pitch() const { return kf_ * w2max_; }          ///< N (U2, U3)
  double max_yaw() const { return 2.0 * km_ * w2max_; }           ///< N m (U4)

 private:
  double kf_;
  double km_;
  double inv_kf_;
  double inv_km_;
  double w2max_;  // wmax^2
};

}  // namespace heliguard::dynamics
