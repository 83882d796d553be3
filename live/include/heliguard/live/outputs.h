// What the service sends the autopilot: its own HEARTBEAT, a COLLISION for each threat, and while
// avoiding the acceleration setpoint, each at its rate; encoded into one buffer, nothing allocated.
#pragma once

#include <heliguard/live/autopilot_link.h>
#include <heliguard/live/udp.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <span>

namespace heliguard::live {

/// One threat as the decision sees it.
struct Threat {
  std::uint32_t address = 0;
  double time_to_closest_approach = 0.0;  ///< s
  double horizontal_miss = 0.0;           ///< m at the closest approach
  double vertical_miss = 0.0;             ///< m at the closest approach
  traffic::mavlink::ThreatLevel level = traffic::mavlink::ThreatLevel::kLow;
  traffic::mavlink::CollisionAction action = traffic::mavlink::CollisionAction::kReport;
};

struct OutputParams {
  double heartbeat_period = 1.0;   ///< s (MAVLink's 1 Hz), > 0
  /// s between setpoints while avoiding, > 0. PX4 leaves offboard mode when setpoints come
  /// slower than 2 Hz; 20 Hz keeps well inside that.
  double setpoint_period = 0.05;
  double collision_period = 1.0;   ///< s between COLLISIONs of one threat at one level, > 0
  std::uint8_t system_id = 1;      ///< the vehicle's system: a companion shares its autopilot's
  std::uint8_t component_id = traffic::mavlink::kComponentOnboardComputer;
  /// Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

struct OutputCounts {
  long heartbeats = 0, collisions = 0, setpoints = 0;
  long send_failures = 0;       ///< sends the kernel refused
  long setpoints_withheld = 0;  ///< due while avoiding, not sent: the autopilot's link is lost
  long threats_over_capacity = 0;  ///< threats beyond kMaxThreats in one update, not reported
};

/// Where the service's datagrams to the autopilot go: a UDP socket (UdpSink) or, in a
/// simulation on one clock, the simulated autopilot itself.
class DatagramSink {
 public:
  virtual ~DatagramSink() = default;
  /// One datagram; false when it could not be sent (counted by the caller).
  virtual bool Send(std::span<const std::uint8_t> datagram) = 0;
};

/// Sends from a socket to one endpoint.
class UdpSink final : public DatagramSink {
 public:
  UdpSink(UdpSocket& socket, const Endpoint& to) : socket_(socket), to_(to) {}
  bool Send(std::span<const std::uint8_t> datagram) override { return socket_.SendTo(datagram, to_); }

 private:
  UdpSocket& socket_;
  Endpoint to_;
};

class AutopilotOutput {
 public:
  static constexpr std::size_t kMaxThreats = 16;

  /// Sends to `sink` (not owned). Throws std::invalid_argument for invalid `params`.
  AutopilotOutput(const OutputParams& params, DatagramSink& sink);
  /// Sends from `socket` to `autopilot`.
  AutopilotOutput(const OutputParams& params, UdpSocket& socket, const Endpoint& autopilot);
  AutopilotOutput(const AutopilotOutput&) = delete;
  AutopilotOutput& operator=(const AutopilotOutput&) = delete;

  /// Sends what is due at monotonic time `now` (s; a period counts as passed to within a
  /// microsecond):
  /// - the HEARTBEAT each heartbeat_period, with MAV_STATE_CRITICAL while `alert` is set (the
  ///   service cannot see the ownship, say) and MAV_STATE_ACTIVE otherwise;
  /// - a COLLISION for each of `threats` each collision_period, and at once when its level or
  ///   action changes;
  /// - while `acceleration_ned` is given (m/s^2, avoiding), a SET_POSITION_TARGET_LOCAL_NED with
  ///   it alone each setpoint_period, to the autopilot `link` names; none while the link is lost
  ///   (counted as withheld: there is no one to command).
  /// `time_boot_ms` is the service's clock in ms for the messages that carry one.
  void Update(double now, std::span<const Threat> threats, const std::optional<Eigen::Vector3d>& acceleration_ned,
              bool alert, const AutopilotLink& link, std::uint32_t time_boot_ms);

  const OutputCounts& counts() const { return counts_; }

 private:
  void Send(std::size_t length);
  struct Reported {
    std::uint32_t address = 0;
    double time = 0.0;
    traffic::mavlink::ThreatLevel level{};
    traffic::mavlink::CollisionAction action{};
    bool used = false;
  };
  OutputParams params_;
  std::optional<UdpSink> udp_;
  DatagramSink& sink_;
  traffic::mavlink::FrameBytes frame_{};
  std::uint8_t sequence_ = 0;
  std::optional<double> last_heartbeat_, last_setpoint_;
  std::array<Reported, kMaxThreats> reported_{};
  OutputCounts counts_;
};

}  // namespace heliguard::live
