// What the service hears, from its datagrams: traffic as ADS-B reports in the ownship's frame,
// the ownship's fixes, the autopilot's heartbeats; everything else counted by reason.
#pragma once

#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/live/autopilot_link.h>
#include <heliguard/live/ownship.h>
#include <heliguard/traffic/skip.h>

#include <cstdint>
#include <optional>
#include <span>

namespace heliguard::live {

/// Where traffic goes (the safety logic's OnReport, or a test).
class TrafficSink {
 public:
  virtual ~TrafficSink() = default;
  virtual void OnReport(const dynamics::AdsbReport& report) = 0;
};

struct InputCounts {
  long gdl90_datagrams = 0;
  long mavlink_datagrams = 0;
  long datagrams_without_frame = 0;  ///< not one frame verified in it (noise, or a format's other stream)
  traffic::SkipCounts skipped;       ///< frames and messages left out, by reason
  long reports = 0;                  ///< traffic reports passed on
  long ownship_fixes = 0;            ///< positions the ownship tracker took
  long autopilot_heartbeats = 0;     ///< heartbeats the autopilot link took
  long other_messages = 0;           ///< verified messages of no use here (another component's heartbeat, ...)
  long before_ownship = 0;           ///< traffic heard before the ownship's first fix: no frame to put it in
  long without_velocity = 0;         ///< traffic without a ground speed and track: the filter needs them
  long own_address = 0;              ///< reports of the ownship's own address (its transponder heard back)
};

/// Decodes each datagram in place and dispatches what it holds; nothing allocates once the
/// ownship's first fix has made its frame (OwnshipTracker). Times are the service's monotonic
/// clock at receipt, s. A traffic report becomes an AdsbReport received and applicable at that
/// time (the link's latency is not known here: SafetyParams::max_latency bounds it, so the
/// service must run with LatencyMode::kAddToReactionTime; kPropagateByAge would take a report's
/// age as zero, and GDL90 carries no time of applicability to do better), in the
/// ownship tracker's frame, with the velocity from its ground speed, track and
/// vertical rate; one without an altitude is put at the ownship's height (the vertical screening
/// can then not set it aside).
class InputDispatcher {
 public:
  /// `own_address`: the ownship's ICAO address, whose reports are its own, not traffic.
  InputDispatcher(OwnshipTracker& ownship, AutopilotLink& autopilot, TrafficSink& traffic,
                  std::optional<std::uint32_t> own_address = std::nullopt)
      : ownship_(ownship), autopilot_(autopilot), traffic_(traffic), own_address_(own_address) {}

  /// A GDL90 datagram (a receiver's Heartbeats, Ownship and Traffic Reports).
  void OnGdl90(std::span<const std::uint8_t> datagram, double now);
  /// A MAVLink datagram (the autopilot's HEARTBEAT, GLOBAL_POSITION_INT, LOCAL_POSITION_NED,
  /// ATTITUDE, and ADSB_VEHICLE it forwards).
  void OnMavlink(std::span<const std::uint8_t> datagram, double now);

  const InputCounts& counts() const { return counts_; }

 private:
  void Traffic(const traffic::TrafficRecord& r, double now);
  OwnshipTracker& ownship_;
  AutopilotLink& autopilot_;
  TrafficSink& traffic_;
  std::optional<std::uint32_t> own_address_;
  InputCounts counts_;
};

}  // namespace heliguard::live
