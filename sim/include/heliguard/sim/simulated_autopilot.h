// The simulated quadrotor as an autopilot on a MAVLink link: the 6-DOF plant and flight
// controller fly the scenario's mission, say where they are (HEARTBEAT, GLOBAL_POSITION_INT,
// LOCAL_POSITION_NED, ATTITUDE), forward the traffic they hear (ADSB_VEHICLE, as PX4 and
// ArduPilot forward their receiver's), and follow a detect-and-avoid service's acceleration
// setpoints (SET_POSITION_TARGET_LOCAL_NED): a closed loop with the live service over the wire.
#pragma once

#include <heliguard/live/outputs.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/sim/closed_loop.h>
#include <heliguard/sim/scenario.h>
#include <heliguard/traffic/geodesy.h>

#include <cstdint>
#include <span>
#include <vector>

namespace heliguard::sim {

struct SimulatedAutopilotParams {
  /// Where the scenario's NED origin is on the Earth (the fixes and the traffic are sent geodetic).
  traffic::Geodetic reference{48.3537, 11.7861, 450.0};
  double attitude_rate = 50.0;   ///< Hz of ATTITUDE and LOCAL_POSITION_NED, > 0
  double heartbeat_period = 1.0;  ///< s, > 0
  /// s without a setpoint after which the autopilot leaves the avoidance and resumes its
  /// mission (the hybrid controller's "clear" restarts the waypoint controller at once; here
  /// the service ends the maneuver by stopping its setpoints). > 0; above the service's
  /// setpoint period.
  double setpoint_timeout = 0.15;
  std::uint8_t system_id = 1;
  /// Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

/// One maneuver as the autopilot flew it: from the first setpoint to the resumption.
struct FlownManeuver {
  double start = 0.0, end = -1.0;  ///< s (end -1: still flying it)
  double heading = 0.0;            ///< of the first setpoint's force, rad from north
  /// The waypoint controller's wind-drag estimate when the maneuver began, m/s^2 NE: it resumes
  /// with it (the hybrid controller also adds it to the maneuver's force, and the service the
  /// one the last WIND_COV stood for).
  Eigen::Vector2d learned_drag = Eigen::Vector2d::Zero();
};

/// Times are the scenario's, s from 0. The vehicle starts at StartState(scenario) toward the
/// waypoint at the cruise (capped by the envelope protection as the hybrid controller caps it);
/// positions go out at the scenario's gps_rate, without its GPS error (the wire's own
/// quantization is the error here), and with them WIND_COV, the wind its waypoint controller's
/// learned drag stands for (the estimate the hybrid controller's maneuver starts with); the
/// traffic is HeardReports(scenario), each report sent at its time of receipt; ATTITUDE and
/// LOCAL_POSITION_NED go at attitude_rate. A setpoint is flown as the hybrid controller's safety
/// mode flies its force: through the tilt inverse (SafetyController::AttitudeFor, exact when the
/// scenario compensates drag), the altitude at the first setpoint held; the waypoint controller
/// resumes with the wind drag it had learned before the maneuver.
class SimulatedAutopilot {
 public:
  /// `out` (not owned) receives the autopilot's datagrams. The scenario's WCERT tables must be
  /// applied (ApplyWcertTable) when it names any. Throws std::invalid_argument for invalid
  /// parameters.
  SimulatedAutopilot(const Scenario& scenario, const SimulatedAutopilotParams& params, live::DatagramSink& out);

  /// Flies to time `t` (not before time()), sending what falls due on the way, in time order.
  void AdvanceTo(double t);
  /// A datagram from the service: its SET_POSITION_TARGET_LOCAL_NED (acceleration only, to this
  /// system) is flown from the next controller tick; other frames are counted.
  void OnDatagram(std::span<const std::uint8_t> datagram);

  double time() const { return vehicle_.time(); }
  const dynamics::QuadrotorState& state() const { return vehicle_.state(); }
  const std::vector<FlownManeuver>& maneuvers() const { return maneuvers_; }
  /// The least horizontal separation from any intruder so far, m, and when.
  double min_separation() const { return min_separation_; }
  double min_separation_time() const { return min_separation_time_; }
  long setpoints() const { return setpoints_; }
  long other_frames() const { return other_frames_; }
  long reports_sent() const { return reports_sent_; }
  /// When the vehicle first arrived at the waypoint (Arrived()), or -1.
  double arrival_time() const { return arrival_time_; }

 private:
  void SendDue(double t);
  void Send(std::size_t length);
  void Measure(double t);

  Scenario scenario_;
  SimulatedAutopilotParams params_;
  live::DatagramSink& out_;
  traffic::LocalNed frame_;
  ClosedLoopQuadrotor vehicle_;
  safety::SafetyController attitude_law_;  // for AttitudeFor alone
  std::vector<IntruderTruth> truth_;
  std::vector<dynamics::AdsbReport> reports_;  // by time of receipt
  std::size_t next_report_ = 0;
  long next_position_ = 0, next_attitude_ = 0, next_heartbeat_ = 0;
  traffic::mavlink::FrameBytes frame_bytes_{};
  std::uint8_t sequence_ = 0;
  // The maneuver: the last setpoint's force and time, the altitude held, the drag learned.
  bool maneuvering_ = false;
  Eigen::Vector2d force_ = Eigen::Vector2d::Zero();
  double last_setpoint_ = 0.0;
  double z_hold_ = 0.0;
  Eigen::Vector2d learned_drag_ = Eigen::Vector2d::Zero();
  std::vector<FlownManeuver> maneuvers_;
  double min_separation_ = 1e300, min_separation_time_ = -1.0, arrival_time_ = -1.0;
  long setpoints_ = 0, other_frames_ = 0, reports_sent_ = 0;
};

}  // namespace heliguard::sim
