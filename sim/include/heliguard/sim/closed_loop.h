// The closed-loop 6-DOF quadrotor: plant, flight controllers at their rate, RK4 integration.
#pragma once

#include <heliguard/automaton/rk4.h>
#include <heliguard/control/flight_controller.h>
#include <heliguard/dynamics/quadrotor_plant.h>
#include <heliguard/dynamics/wind.h>

#include <memory>

namespace heliguard::sim {

/// Simulates the quadrotor with its flight-control stack: the plant is integrated with RK4 at
/// a fixed `step` (default 1 ms); the controllers run every `period / step` steps (the period
/// must be a whole number of steps) and their motor speeds are held in between (zero-order
/// hold); the wind is sampled at the start of each step and held over it. Step() does not
/// allocate.
class ClosedLoopQuadrotor {
 public:
  /// What the controller is asked to do at each tick.
  enum class Command { kWaypoint, kAttitude, kAttitudeHoldingAltitude };

  /// Throws std::invalid_argument for invalid parameters, a non-positive step, or a controller
  /// period that is not a whole number of steps.
  ClosedLoopQuadrotor(const dynamics::QuadrotorParams& quad,
                      const control::FlightControllerParams& control = {}, double step = 1e-3,
                      std::shared_ptr<const dynamics::WindModel> wind = nullptr);

  /// Puts the vehicle in state `x` at time `t` (s); the controller restarts at its next tick.
  void Reset(const dynamics::QuadrotorState& x, double t = 0.0);
  /// Fly to `waypoint_ned` (m) holding `yaw` (rad).
  void SetWaypoint(const Eigen::Vector3d& waypoint_ned, double yaw = 0.0);
  /// Track the given attitude and altitude references instead of a waypoint.
  void HoldAttitude(const control::AttitudeReference& attitude,
                    const control::AltitudeReference& altitude);

  /// Track `attitude` while the waypoint controller's vertical channel holds `z_hold` (NED z,
  /// m): the safety maneuver's law (FlightController::TrackAttitudeHoldingAltitude).
  void HoldAttitudeAtAltitude(const control::AttitudeReference& attitude, double z_hold);
  /// Back to the waypoint, the waypoint controller restarted bumplessly from the state now with
  /// `disturbance` as its wind-drag estimate (m/s^2 NE), as the hybrid controller's "clear" does.
  void ResumeWaypoint(const Eigen::Vector2d& disturbance);
  /// One integration step.
  void Step();
  /// Steps until time() >= t_end (to within a tenth of a step).
  void AdvanceTo(double t_end);

  const dynamics::QuadrotorState& state() const { return x_; }
  double time() const { return t0_ + static_cast<double>(steps_) * step_; }
  double step() const { return step_; }
  Command command() const { return command_; }
  /// Output of the latest controller tick.
  const control::FlightControlOutput& control() const { return controller_.output(); }
  const control::FlightController& controller() const { return controller_; }
  const dynamics::QuadrotorPlant& plant() const { return plant_; }
  /// The wind applied over the latest step, m/s.
  const Eigen::Vector3d& wind() const { return input_.wind_ned; }

 private:
  dynamics::QuadrotorPlant plant_;
  control::FlightController controller_;
  std::shared_ptr<const dynamics::WindModel> wind_;
  automaton::Rk4<dynamics::QuadrotorState> rk4_;
  double step_;
  long steps_per_tick_;
  long ticks_countdown_ = 0;
  long steps_ = 0;
  double t0_ = 0.0;
  Command command_ = Command::kWaypoint;
  control::AttitudeReference attitude_ref_;
  control::AltitudeReference altitude_ref_;
  double z_hold_ = 0.0;
  dynamics::QuadrotorState x_ = dynamics::QuadrotorState::Zero();
  dynamics::PlantInput input_;
};

}  // namespace heliguard::sim
