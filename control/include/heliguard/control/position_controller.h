// Waypoint position controller with dynamic-surface-control filters (ref [39] of the paper).
#pragma once

#include <heliguard/control/sliding_mode.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/dynamics/quadrotor_state.h>

#include <Eigen/Core>

#include <array>

namespace heliguard::control {

/// Parameters of DscPositionController. The loops are nested with a ratio of about three
/// between bandwidths (position 0.5, velocity 2, attitude ~6 rad/s), so each inner loop looks
/// instantaneous to the one outside it; the DSC filter time constants (0.05 s on the velocity
/// reference, 0.02 s on the angles) are a few controller periods, short against those loops.
/// The position gain 0.5 1/s leaves the cruise speed at 56 m from the waypoint, where the
/// deceleration it asks for (K1 v = 14 m/s^2) is what the tilt limit allows.
struct PositionControllerParams {
  double cruise_speed = 28.3;      ///< horizontal speed limit, m/s, > 0
  double max_vertical_speed = 5.0;  ///< climb and descent speed limit, m/s, > 0
  double position_gain = 0.5;      ///< K1, horizontal position error to velocity, 1/s, > 0
  double velocity_gain = 2.0;      ///< K2, velocity error to acceleration, 1/s, > 0
  /// Ki on the integral of the velocity error, 1/s^2, >= 0. It learns the unknown wind drag
  /// (ct |V_wind| / m = 4.7 m/s^2 in the paper's wind) so the waypoint is held without offset;
  /// with K2 = 2 the velocity loop s^2 + K2 s + Ki has a double pole at 1 rad/s.
  double velocity_integral_gain = 1.0;
  double integral_limit = 8.0;     ///< bound on |Ki integral|, m/s^2, > 0
  double velocity_filter_time = 0.05;  ///< DSC filter on the velocity reference, s, > 0
  double attitude_filter_time = 0.02;  ///< DSC filter on roll/pitch/yaw commands, s, > 0
  double vertical_gain = 1.0;       ///< altitude reference gain, 1/s, > 0
  double vertical_filter_time = 0.3;  ///< DSC filter on the climb-rate reference, s, > 0
  double max_vertical_acceleration = 3.0;  ///< bound on the reference's zddot, m/s^2, > 0
  /// Share of the maximum thrust the commanded acceleration may use, in (0, 1]; the rest is
  /// left to the altitude loop, so that a hard horizontal acceleration does not cost altitude.
  double thrust_margin = 0.9;
  double max_tilt = 0.96;          ///< largest commanded roll/pitch, rad (55 deg), in (0, 1.4]

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// One tick of the position controller.
struct PositionControlOutput {
  AttitudeReference attitude;         ///< for SlidingModeAttitudeController
  AltitudeReference altitude;         ///< for SlidingModeAltitudeController
  Eigen::Vector2d velocity_reference = Eigen::Vector2d::Zero();  ///< filtered, NE, m/s
  Eigen::Vector2d acceleration_command = Eigen::Vector2d::Zero();  ///< NE, m/s^2 (drag included)
  double desired_thrust = 0.0;        ///< N, the thrust the commanded acceleration needs
  bool tilt_limited = false;          ///< the acceleration command was cut to max_tilt
};

/// Dynamic surface control for the translational double integrator, run at a fixed period
/// `dt` with zero-order hold:
///   surface 1: e1 = p - p_waypoint (horizontal); virtual velocity -K1 e1, cut to cruise_speed,
///              through a first-order DSC filter (its derivative comes from the filter, not from
///              differentiating the command);
///   surface 2: e2 = v - v_filtered; a = v_filtered' - K2 e2 - Ki int(e2) + (ct/m) v;
///   the acceleration becomes roll and pitch for vertical equilibrium at the current yaw,
///   theta_d = atan2(-a_x, f_z), phi_d = atan2(a_y cos(theta_d), f_z) with f_z = g - zddot_ref
///   (the exact inverse of the ZYX thrust direction), filtered again to give the rates the
///   attitude controller needs.
/// The vertical channel is a rate-limited first-order reference (vertical_gain, max_vertical_speed)
/// with a DSC filter on the rate; SlidingModeAltitudeController tracks it.
/// The horizontal acceleration is cut so that the tilt stays below max_tilt and the thrust it
/// needs, m sqrt(|a|^2 + f_z^2), below thrust_margin times the maximum; the integral is frozen
/// while the cut is active (anti-windup).
class DscPositionController {
 public:
  DscPositionController(const dynamics::QuadrotorParams& quad, const PositionControllerParams& params,
                        double dt);

  /// Starts the filters at the current state (velocity, attitude, altitude), so that taking
  /// over from another controller is bumpless, and sets the integral to give `disturbance`
  /// (m/s^2, NE; see disturbance_estimate(); zero: forget it; ignored when Ki = 0).
  void Reset(const dynamics::QuadrotorState& x, const Eigen::Vector2d& disturbance = Eigen::Vector2d::Zero());

  /// The horizontal acceleration the integral adds, -Ki int(e2), m/s^2 NE: in steady flight the
  /// drag of the wind, which the (ct/m) v feed-forward of the ground velocity does not know.
  Eigen::Vector2d disturbance_estimate() const { return -params_.velocity_integral_gain * velocity_integral_; }

  /// Waypoint in NED (m) and yaw to hold (rad).
  void SetTarget(const Eigen::Vector3d& waypoint_ned, double yaw = 0.0);
  const Eigen::Vector3d& target() const { return target_; }

  /// One tick: advances the filters by dt. Allocation-free.
  const PositionControlOutput& Update(const dynamics::QuadrotorState& x);

  const PositionControllerParams& params() const { return params_; }

 private:
  dynamics::QuadrotorParams quad_;
  PositionControllerParams params_;
  double dt_;
  double tan_max_tilt_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double target_yaw_ = 0.0;
  // Filter and integrator state.
  Eigen::Vector2d velocity_filter_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_integral_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d angle_filter_ = Eigen::Vector3d::Zero();
  double z_ref_ = 0.0;
  double z_rate_ref_ = 0.0;
  PositionControlOutput out_;
};

/// One point of a predicted return (PredictReturn): `time` s after its start, the horizontal
/// position (m, NE) and ground velocity (m/s, NE).
struct ReturnSample {
  double time = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();
};

/// The horizontal flight the waypoint controller makes when it takes over (Reset) at a state
/// that is not its own: samples every `sample_period`, the first at the start. `settled` is the
/// first sample from which on the flight is the controller's steady cruise (its velocity within
/// kSettledSpeed of the velocity reference, the command inside the tilt limit, the acceleration
/// below kSettledAcceleration); `count` when the horizon ended first.
struct PredictedReturn {
  static constexpr int kCapacity = 160;
  static constexpr double kSettledSpeed = 0.5;         ///< m/s
  static constexpr double kSettledAcceleration = 0.5;  ///< m/s^2
  std::array<ReturnSample, kCapacity> samples{};
  int count = 0;
  int settled = 0;
};

/// How PredictReturn integrates (see there).
struct ReturnModel {
  double response_time = 0.25;  ///< s, >= 0 (fitted to the 6-DOF: ClosedLoopTest)
  double step = 0.01;           ///< s, > 0
  double sample_period = 0.1;   ///< s, > 0
  double horizon = 15.0;        ///< s, > 0
};

/// Predicts the waypoint controller's return from horizontal position `position` (m, NE) and
/// ground velocity `velocity` (m/s, NE) toward `waypoint` (m, NE), with the wind drag it starts
/// from (`disturbance`, Reset()'s), at a fixed altitude: DscPositionController's horizontal law
/// itself (surfaces 1 and 2, the DSC filter, the integral with its anti-windup, the tilt and
/// thrust cut at f_z = g) flown on a point mass whose drag is (ct/m) times the air velocity and
/// whose wind is the one `disturbance` stands for, with the thrust's direction following the
/// command through a first-order lag of `response_time` s (the attitude loop). Integrated at
/// `step` s for at most `horizon` s (sample_period a multiple of step; at most kCapacity
/// samples). What it leaves out, the attitude dynamics beyond the lag and the thrust's
/// vertical share in a steep turn, is bounded against the 6-DOF closed loop in
/// ClosedLoopTest.TheReturnIsWhatPredictReturnSays. Allocation-free.
/// `force` is the horizontal specific force (m/s^2, NE) the thrust gives at the start
/// (HorizontalSpecificForce of the state). Throws std::invalid_argument for a model out of range.
void PredictReturn(const dynamics::QuadrotorParams& quad, const PositionControllerParams& params,
                   const Eigen::Vector2d& position, const Eigen::Vector2d& velocity, const Eigen::Vector2d& force,
                   const Eigen::Vector2d& waypoint, const Eigen::Vector2d& disturbance, const ReturnModel& model,
                   PredictedReturn& out);

/// The horizontal specific force (m/s^2, NE) of the thrust at state x's attitude when it holds
/// the altitude (its vertical share equal to g): -g (R e3)_NE / (R e3)_D.
Eigen::Vector2d HorizontalSpecificForce(const dynamics::QuadrotorState& x, double gravity);

}  // namespace heliguard::control
