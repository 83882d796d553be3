// The 6-DOF quadrotor plant of paper eq. (2), in NED with ZYX Euler angles.
#pragma once

#include <heliguard/dynamics/motor_mixer.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/dynamics/quadrotor_state.h>
#include <heliguard/dynamics/wind.h>

#include <Eigen/Core>

namespace heliguard::dynamics {

/// What the plant sees over one integration step (held constant over it, zero-order hold).
struct PlantInput {
  ControlInputs u = ControlInputs::Zero();  ///< U1..U4 of eq. (1) (N, N, N, N m)
  double rotor_speed_sum = 0.0;             ///< Omega = -w1 + w2 - w3 + w4, rad/s
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();  ///< air velocity in W, m/s
};

/// Eq. (2) with these conventions (the paper's are loose):
///   Xdot     = V
///   Thetadot = W(phi, theta) omega          (ZYX Euler-rate map, singular at theta = +-90 deg)
///   Vdot     = g e3 + (1/m) (-ct (V - V_wind) + R_BW [0 0 -U1]^T)   (thrust along body -z)
///   omegadot = I^-1 (-omega x I omega - omega x (Ir Omega e3) - cr omega o |omega|
///                    + [U2 l, U3 l, U4]^T)
/// with R_BW = Rz(psi) Ry(theta) Rx(phi). Rotational drag is applied per axis with the sign of
/// the rate (cr w|w|). At hover (level, U1 = m g, no wind) every derivative is zero.
class QuadrotorPlant {
 public:
  /// Throws std::invalid_argument if `params` is invalid.
  explicit QuadrotorPlant(const QuadrotorParams& params);

  const QuadrotorParams& params() const { return params_; }

  /// Writes dx/dt into `xdot`. Allocation-free.
  void Derivative(const QuadrotorState& x, const PlantInput& in, QuadrotorState& xdot) const;

  /// The flow with the motors held at `motor_speeds` (rad/s), in `wind` (null: still air) at
  /// time `t` (s) and the state's position: what the hybrid controller's modes integrate, and
  /// sim::LoneLeg with them. Allocation-free.
  void HeldMotorsDerivative(double t, const QuadrotorState& x, const Eigen::Vector4d& motor_speeds,
                            const WindModel* wind, QuadrotorState& xdot) const;

  /// PlantInput from motor speeds (rad/s) and wind (m/s), via eq. (1).
  PlantInput InputFromMotors(const Eigen::Vector4d& motor_speeds,
                             const Eigen::Vector3d& wind_ned) const;

 private:
  QuadrotorParams params_;
  MotorMixer mixer_;
  double inv_mass_;
  Eigen::Vector3d inertia_;
  Eigen::Vector3d inv_inertia_;
};

/// Body-to-world rotation R_BW for ZYX Euler angles [roll, pitch, yaw] (rad).
Eigen::Matrix3d RotationBodyToWorld(const Eigen::Vector3d& euler);

}  // namespace heliguard::dynamics
