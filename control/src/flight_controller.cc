// Composition of the flight-control stack.
#include <heliguard/control/flight_controller.h>

#include <heliguard/common/validate.h>

namespace heliguard::control {

void FlightControllerParams::Validate() const {
  common::RequirePositive("FlightControllerParams", "rate_hz", rate_hz, "Hz");
  position.Validate();
  attitude.roll.Validate("AttitudeControllerGains.roll");
  attitude.pitch.Validate("AttitudeControllerGains.pitch");
  attitude.yaw.Validate("AttitudeControllerGains.yaw");
  altitude.Validate("AltitudeControllerGains");
}

FlightController::FlightController(const dynamics::QuadrotorParams& quad,
                                   const FlightControllerParams& params)
    : params_((params.Validate(), params)),
      period_(1.0 / params.rate_hz),
      mixer_(quad),
      position_(quad, params.position, 1.0 / params.rate_hz),
      attitude_(quad, params.attitude),
      altitude_(quad, params.altitude) {}

void FlightController::Reset(const dynamics::QuadrotorState& x, const Eigen::Vector2d& disturbance) {
  position_.Reset(x, disturbance);
  rotor_speed_sum_ = 0.0;
}

void FlightController::SetWaypoint(const Eigen::Vector3d& waypoint_ned, double yaw) {
  position_.SetTarget(waypoint_ned, yaw);
  position_target_yaw_ = yaw;
}

const FlightControlOutput& FlightController::Update(const dynamics::QuadrotorState& x) {
  position_out_ = position_.Update(x);
  return Finish(x, position_out_.attitude, position_out_.altitude);
}

const FlightControlOutput& FlightController::TrackAttitude(const dynamics::QuadrotorState& x,
                                                           const AttitudeReference& attitude,
                                                           const AltitudeReference& altitude) {
  return Finish(x, attitude, altitude);
}

const FlightControlOutput& FlightController::TrackAttitudeHoldingAltitude(const dynamics::QuadrotorState& x,
                                                                         const AttitudeReference& attitude,
                                                                         double z_hold) {
  const Eigen::Vector3d waypoint = position_.target();
  position_.SetTarget({waypoint.x(), waypoint.y(), z_hold}, position_target_yaw_);
  position_out_ = position_.Update(x);
  position_.SetTarget(waypoint, position_target_yaw_);
  return Finish(x, attitude, position_out_.altitude);
}

const FlightControlOutput& FlightController::Finish(const dynamics::QuadrotorState& x,
                                                    const AttitudeReference& attitude,
                                                    const AltitudeReference& altitude) {
  out_.attitude = attitude;
  out_.altitude = altitude;
  out_.desired[0] = altitude_.Compute(x, altitude);
  out_.desired.tail<3>() = attitude_.Compute(x, attitude, rotor_speed_sum_);
  out_.motors = mixer_.Allocate(out_.desired);
  rotor_speed_sum_ = dynamics::MotorMixer::RotorSpeedSum(out_.motors.motor_speeds);
  return out_;
}

}  // namespace heliguard::control
