// A scenario flown by the simulated autopilot (SimulatedAutopilot) with the live service
// (live::ServiceCore) commanding it over MAVLink: on one simulated clock with the datagrams
// passed in memory (deterministic: the wire's quantization without its jitter), or over
// loopback UDP with the service on its own thread and the monotonic clock (both).
#pragma once

#include <heliguard/live/service.h>
#include <heliguard/sim/scenario.h>
#include <heliguard/sim/simulated_autopilot.h>

#include <atomic>
#include <vector>

namespace heliguard::sim {

/// The service's parameters that fly `scenario`'s safety logic (its SafetyParams, which must
/// add the latency to the reaction time; its quadrotor, waypoint controller, track check and
/// GPS sigma; its waypoint, put on the Earth at `reference`, the ownship's frame's origin too).
/// Ports: loopback, chosen by the system; no GDL90 input. Throws std::invalid_argument when
/// the scenario's latency mode is not kAddToReactionTime.
live::ServiceParams ServiceParamsFor(const Scenario& scenario, const traffic::Geodetic& reference);

struct WireLoopResult {
  std::vector<live::DaaEvent> events;    ///< the service's, in order
  std::vector<FlownManeuver> maneuvers;  ///< as the autopilot flew them
  double min_separation = 0.0, min_separation_time = 0.0;  ///< horizontal, m and s
  double arrival_time = -1.0;
  long setpoints = 0;         ///< the autopilot took
  long reports_sent = 0;      ///< ADSB_VEHICLE the autopilot forwarded
  live::InputCounts inputs;   ///< the service's
  live::OutputCounts outputs;
  /// The autopilot's position at each 0.1 s of scenario time, m NED, with its time, s.
  std::vector<std::pair<double, Eigen::Vector3d>> path;
  /// UDP only, s of the monotonic clock (the service's divided by the time scale):
  /// - from the service taking each traffic datagram off its socket to the decision's end;
  std::vector<double> decision_latency;
  /// - from the autopilot's send of each ADSB_VEHICLE to the end of the decision on it (the
  ///   kernel's loopback and the service's wake-up included);
  std::vector<double> send_to_decision;
  /// - from a decision to the send of the setpoint it led to.
  std::vector<double> setpoint_latency;
};

/// On one clock, in controller ticks of the scenario's quadrotor: the autopilot flies a tick,
/// its datagrams reach the service stamped with their time, the service decides, and its
/// datagrams reach the autopilot before the next tick. For scenario.duration s. `log` (may be
/// null) receives the service's JSON lines.
WireLoopResult FlyInMemory(const Scenario& scenario, const live::ServiceParams& service,
                           const SimulatedAutopilotParams& autopilot, std::FILE* log = nullptr);

/// Over loopback UDP, the service (ServiceParams::time_scale set to `time_scale`) on a thread of
/// its own, the autopilot paced by the monotonic clock at the same factor, for
/// scenario.duration s of scenario time (or until `stop` is set).
WireLoopResult FlyOverUdp(const Scenario& scenario, live::ServiceParams service,
                          const SimulatedAutopilotParams& autopilot, double time_scale, std::FILE* log = nullptr,
                          const std::atomic<bool>* stop = nullptr);

/// The autopilot alone, for a service running elsewhere (heliguard_daa): flies the scenario
/// paced by the monotonic clock at `time_scale`, sending from `socket` to `service` and taking
/// the setpoints that reach `socket`, for scenario.duration s (or until `stop` is set). The
/// result holds the autopilot's side only (no events, counts or latencies of the service).
WireLoopResult FlyAutopilotOverUdp(const Scenario& scenario, const SimulatedAutopilotParams& autopilot,
                                   live::UdpSocket& socket, const live::Endpoint& service, double time_scale,
                                   const std::atomic<bool>* stop = nullptr);

}  // namespace heliguard::sim
