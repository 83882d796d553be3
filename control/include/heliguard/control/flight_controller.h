// The quadrotor's flight-control stack: DSC waypoint controller over sliding-mode inner loops.
#pragma once

#include <heliguard/control/position_controller.h>
#include <heliguard/control/sliding_mode.h>
#include <heliguard/dynamics/motor_mixer.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/dynamics/quadrotor_state.h>

namespace heliguard::control {

/// Parameters of the whole stack. All loops run at `rate_hz` (default 500 Hz, a common
/// attitude-loop rate for small autopilots); outputs are held between ticks.
struct FlightControllerParams {
  double rate_hz = 500.0;  ///< controller rate, Hz, > 0
  PositionControllerParams position;
  AttitudeControllerGains attitude;
  SlidingModeGains altitude{2.0, 10.0, 2.0};

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// One tick's output and the references behind it (for logs and plots).
struct FlightControlOutput {
  AttitudeReference attitude;     ///< what the attitude controller tracked
  AltitudeReference altitude;     ///< what the altitude controller tracked
  dynamics::ControlInputs desired = dynamics::ControlInputs::Zero();  ///< U before allocation
  dynamics::MotorCommand motors;            ///< allocation result (applied U, motor speeds)
};

/// Composes DscPositionController, SlidingModeAttitudeController,
/// SlidingModeAltitudeController and MotorMixer. Waypoint flight calls Update(); a mode that
/// commands attitude itself (the safety maneuver, a test) calls TrackAttitude(). Both are
/// allocation-free.
class FlightController {
 public:
  explicit FlightController(const dynamics::QuadrotorParams& quad, const FlightControllerParams& params = {});

  /// Re-initialises the filters at `x` (bumpless take-over) and forgets the last Omega; the
  /// waypoint controller's integral starts at `disturbance` (DscPositionController::Reset).
  void Reset(const dynamics::QuadrotorState& x, const Eigen::Vector2d& disturbance = Eigen::Vector2d::Zero());
  /// The wind drag the waypoint controller has learned, m/s^2 NE
  /// (DscPositionController::disturbance_estimate).
  Eigen::Vector2d disturbance_estimate() const { return position_.disturbance_estimate(); }
  /// Waypoint in NED (m) and yaw (rad).
  void SetWaypoint(const Eigen::Vector3d& waypoint_ned, double yaw = 0.0);

  /// One tick of waypoint flight.
  const FlightControlOutput& Update(const dynamics::QuadrotorState& x);
  /// One tick tracking `attitude` while the waypoint controller's vertical channel brings the
  /// vehicle to altitude `z_hold` (NED z, m) smoothly (its rate and acceleration limits): the
  /// safety maneuver's "altitude held". The horizontal waypoint is kept for the return.
  const FlightControlOutput& TrackAttitudeHoldingAltitude(const dynamics::QuadrotorState& x,
                                                          const AttitudeReference& attitude,
                                                          double z_hold);
  /// One tick tracking the given attitude and altitude references directly.
  const FlightControlOutput& TrackAttitude(const dynamics::QuadrotorState& x,
                                           const AttitudeReference& attitude,
                                           const AltitudeReference& altitude);

  double period() const { return period_; }  ///< s
  const FlightControlOutput& output() const { return out_; }
  const PositionControlOutput& position_output() const { return position_out_; }
  const FlightControllerParams& params() const { return params_; }
  double target_yaw() const { return position_target_yaw_; }
  /// The waypoint the position controller flies to, m NED.
  const Eigen::Vector3d& waypoint() const { return position_.target(); }

 private:
  const FlightControlOutput& Finish(const dynamics::QuadrotorState& x, const AttitudeReference& attitude,
                                    const AltitudeReference& altitude);

  FlightControllerParams params_;
  double period_;
  dynamics::MotorMixer mixer_;
  DscPositionController position_;
  SlidingModeAttitudeController attitude_;
  SlidingModeAltitudeController altitude_;
  double rotor_speed_sum_ = 0.0;
  double position_target_yaw_ = 0.0;
  PositionControlOutput position_out_;
  FlightControlOutput out_;
};

}  // namespace heliguard::control
