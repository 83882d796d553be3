// Closed-loop stepping of the quadrotor.
#include <heliguard/sim/closed_loop.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::sim {

ClosedLoopQuadrotor::ClosedLoopQuadrotor(const dynamics::QuadrotorParams& quad,
                                         const control::FlightControllerParams& control,
                                         double step,
                                         std::shared_ptr<const dynamics::WindModel> wind)
    : plant_(quad), controller_(quad, control), wind_(std::move(wind)), step_(step) {
  if (!(std::isfinite(step) && step > 0.0)) {
    throw std::invalid_argument("ClosedLoopQuadrotor.step = " + std::to_string(step) +
                                " s is out of range: must be finite and > 0");
  }
  const double ratio = controller_.period() / step;
  steps_per_tick_ = std::lround(ratio);
  if (steps_per_tick_ < 1 || std::abs(ratio - static_cast<double>(steps_per_tick_)) > 1e-9 * ratio) {
    throw std::invalid_argument("ClosedLoopQuadrotor.step = " + std::to_string(step) +
                                " s is out of range: the controller period " +
                                std::to_string(controller_.period()) +
                                " s must be a whole number of steps");
  }
  Reset(x_, 0.0);
}

void ClosedLoopQuadrotor::Reset(const dynamics::QuadrotorState& x, double t) {
  x_ = x;
  t0_ = t;
  steps_ = 0;
  ticks_countdown_ = 0;
  controller_.Reset(x);
}

void ClosedLoopQuadrotor::SetWaypoint(const Eigen::Vector3d& waypoint_ned, double yaw) {
  controller_.SetWaypoint(waypoint_ned, yaw);
  if (command_ != Command::kWaypoint) controller_.Reset(x_);
  command_ = Command::kWaypoint;
}

void ClosedLoopQuadrotor::HoldAttitude(const control::AttitudeReference& attitude,
                                       const control::AltitudeReference& altitude) {
  attitude_ref_ = attitude;
  altitude_ref_ = altitude;
  command_ = Command::kAttitude;
}

void ClosedLoopQuadrotor::HoldAttitudeAtAltitude(const control::AttitudeReference& attitude, double z_hold) {
  attitude_ref_ = attitude;
  z_hold_ = z_hold;
  command_ = Command::kAttitudeHoldingAltitude;
}

void ClosedLoopQuadrotor::ResumeWaypoint(const Eigen::Vector2d& disturbance) {
  controller_.Reset(x_, disturbance);
  command_ = Command::kWaypoint;
}

void ClosedLoopQuadrotor::Step() {
  const double t = time();
  if (ticks_countdown_ == 0) {
    const control::FlightControlOutput& out =
        command_ == Command::kWaypoint   ? controller_.Update(x_)
        : command_ == Command::kAttitude ? controller_.TrackAttitude(x_, attitude_ref_, altitude_ref_)
                                         : controller_.TrackAttitudeHoldingAltitude(x_, attitude_ref_, z_hold_);
    input_.u = plant_.InputFromMotors(out.motors.motor_speeds, input_.wind_ned).u;
    input_.rotor_speed_sum = dynamics::MotorMixer::RotorSpeedSum(out.motors.motor_speeds);
    ticks_countdown_ = steps_per_tick_;
  }
  input_.wind_ned = wind_ ? wind_->VelocityAt(t, dynamics::Position(x_)) : Eigen::Vector3d::Zero();
  const dynamics::QuadrotorPlant& plant = plant_;
  const dynamics::PlantInput& input = input_;
  rk4_.Step([&plant, &input](double, const dynamics::QuadrotorState& x,
                             dynamics::QuadrotorState& xdot) { plant.Derivative(x, input, xdot); },
            t, step_, x_);
  --ticks_countdown_;
  ++steps_;
}

void ClosedLoopQuadrotor::AdvanceTo(double t_end) {
  while (time() < t_end - 0.1 * step_) Step();
}

}  // namespace heliguard::sim
