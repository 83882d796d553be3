// Sliding-mode attitude and altitude controllers producing U1..U4 (refs [37], [39] of the paper).
#pragma once

#include <heliguard/dynamics/motor_mixer.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/dynamics/quadrotor_state.h>

#include <Eigen/Core>

namespace heliguard::control {

/// Gains of one sliding surface s = edot + lambda e, driven by
/// sdot = -k sat(s / boundary). The boundary layer replaces sign(s) by a saturation so that the
/// control is continuous (no chattering at the 500 Hz sample rate); inside it s decays at the
/// rate k / boundary, after which e decays at the rate lambda.
struct SlidingModeGains {
  double lambda = 1.0;    ///< surface slope, 1/s, > 0
  double k = 1.0;         ///< reaching gain, (unit of e)/s^2, > 0
  double boundary = 1.0;  ///< boundary-layer half-width, (unit of e)/s, > 0

  /// Throws std::invalid_argument naming `who`.field when a gain is not finite and > 0.
  void Validate(const char* who) const;
};

/// Desired attitude with its first two derivatives (rad, rad/s, rad/s^2), [roll, pitch, yaw].
struct AttitudeReference {
  Eigen::Vector3d angles = Eigen::Vector3d::Zero();
  Eigen::Vector3d rates = Eigen::Vector3d::Zero();
  Eigen::Vector3d accelerations = Eigen::Vector3d::Zero();
};

/// Desired altitude (NED z, m; negative is up) with its derivatives (m/s, m/s^2).
struct AltitudeReference {
  double z = 0.0;
  double z_rate = 0.0;
  double z_acceleration = 0.0;
};

/// Sliding-mode attitude gains, one surface per Euler angle. Defaults: roll and pitch settle a
/// 30 deg step into +-2 % within 0.8 s with under 2 % overshoot (measured: 0.68 s, none; see
/// tests/sim_closed_loop_test.cc); lambda = 6
/// keeps the rate the surface asks for, lambda |e| = 3.1 rad/s at 30 deg, below the rate at
/// which the paper's large rotational drag (cr = 0.1) eats the whole torque authority
/// (sqrt(l kf wmax^2 / cr) = 3.8 rad/s). Yaw is slower: its authority (U4) is small.
struct AttitudeControllerGains {
  SlidingModeGains roll{6.0, 60.0, 1.0};
  SlidingModeGains pitch{6.0, 60.0, 1.0};
  SlidingModeGains yaw{3.0, 20.0, 1.0};
};

/// Sliding-mode attitude control (equivalent control plus a saturated switching term): the
/// Euler-angle acceleration that drives each surface to zero is mapped through the exact
/// kinematics (W^-1, including the Wdot omega term) to body angular accelerations, and the model
/// terms (gyroscopic, rotor gyroscopic with the last Omega, rotational drag) are cancelled.
/// Outputs U2, U3 (N) and U4 (N m). Stateless; allocation-free.
class SlidingModeAttitudeController {
 public:
  SlidingModeAttitudeController(const dynamics::QuadrotorParams& params, const AttitudeControllerGains& gains);

  /// Returns [U2, U3, U4] for state `x`; `rotor_speed_sum` is the Omega currently applied.
  Eigen::Vector3d Compute(const dynamics::QuadrotorState& x, const AttitudeReference& ref,
                          double rotor_speed_sum) const;

  const AttitudeControllerGains& gains() const { return gains_; }

 private:
  dynamics::QuadrotorParams params_;
  AttitudeControllerGains gains_;
  Eigen::Vector3d lambda_, k_, inv_boundary_;
};

/// Sliding-mode altitude control: outputs the total thrust U1 (N) that makes the vertical
/// surface decay, divided by cos(phi) cos(theta) for the current tilt, and clamped to
/// [0, 4 kf wmax^2]. The drag it compensates is ct VZ (the controller does not know the wind).
/// Default gains: the surface slope 2 1/s gives a climb that follows the reference with a lag of
/// about 0.5 s; the reaching rate k / boundary = 5 1/s is well inside the 500 Hz loop.
class SlidingModeAltitudeController {
 public:
  SlidingModeAltitudeController(const dynamics::QuadrotorParams& params,
                                const SlidingModeGains& gains = {2.0, 10.0, 2.0});

  double Compute(const dynamics::QuadrotorState& x, const AltitudeReference& ref) const;

  const SlidingModeGains& gains() const { return gains_; }

 private:
  dynamics::QuadrotorParams params_;
  SlidingModeGains gains_;
  double max_thrust_;
};

/// Wraps an angle to [-pi, pi).
double WrapAngle(double angle);

}  // namespace heliguard::control
