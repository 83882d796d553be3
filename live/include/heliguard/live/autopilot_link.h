// Whether the autopilot is there: its HEARTBEATs, which say who it is (the system and component
// that setpoints go to), whether it is armed, and when the link counts as lost.
#pragma once

#include <heliguard/traffic/mavlink_autopilot.h>

#include <cstdint>
#include <optional>

namespace heliguard::live {

struct AutopilotLinkParams {
  /// s without the autopilot's HEARTBEAT (sent at 1 Hz) after which the link is lost: the
  /// service then commands nothing and says so. > 0, finite.
  double lost_after = 3.0;
  /// Only this MAVLink system's autopilot; empty: the first autopilot heard.
  std::optional<std::uint8_t> system_id;
  /// Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

/// Times are the service's monotonic clock at receipt, s.
class AutopilotLink {
 public:
  /// Throws std::invalid_argument for invalid `params`.
  explicit AutopilotLink(const AutopilotLinkParams& params);

  /// A HEARTBEAT and the frame it came in; whether it was the autopilot's. Heartbeats whose
  /// autopilot field is MAV_AUTOPILOT_INVALID (ground stations, companions, this service) or from
  /// another system than the autopilot's are not.
  bool OnHeartbeat(const traffic::mavlink::FrameHeader& from, const traffic::mavlink::Heartbeat& h, double now);

  /// The autopilot's HEARTBEAT came within lost_after of `now` (and not after it).
  bool alive(double now) const;
  /// Its MAV_MODE_FLAG_SAFETY_ARMED, from the last HEARTBEAT (false before one).
  bool armed() const { return armed_; }
  /// Who it is (empty before its first HEARTBEAT).
  std::optional<std::uint8_t> system_id() const { return system_id_; }
  std::uint8_t component_id() const { return component_id_; }
  long heartbeats() const { return heartbeats_; }

 private:
  AutopilotLinkParams params_;
  std::optional<std::uint8_t> system_id_;
  std::uint8_t component_id_ = traffic::mavlink::kComponentAutopilot;
  double last_ = 0.0;
  bool armed_ = false;
  long heartbeats_ = 0;
};

}  // namespace heliguard::live
