// Recorded traffic replayed over UDP as a receiver or an autopilot would send it: GDL90 (a
// Heartbeat each whole second, then the reports) or MAVLink 2 ADSB_VEHICLE, at real time or a
// speed-up factor, on the steady clock.
#pragma once

#include <heliguard/live/udp.h>
#include <heliguard/traffic/record.h>

#include <atomic>
#include <cstdint>
#include <vector>

namespace heliguard::live {

enum class ReplayWire { kGdl90, kMavlink };

/// One datagram of a replay and when it is sent, s after the replay starts (at speed 1).
struct ReplayDatagram {
  double at = 0.0;
  std::vector<std::uint8_t> bytes;
};

struct ReplayPlan {
  std::vector<ReplayDatagram> datagrams;  ///< in time order
  long without_time = 0;  ///< records left out: no time to send them at
  long ownship = 0;       ///< MAVLink only: GDL90 Ownship Reports left out (ADSB_VEHICLE is traffic)
};

/// One datagram per record that has a time, in time order (records of one time in their order),
/// times from the earliest. Throws std::invalid_argument naming the record (its index and
/// address) and the field that does not fit the wire.
ReplayPlan PlanReplay(const std::vector<traffic::TrafficRecord>& records, ReplayWire wire);

struct ReplayResult {
  long sent = 0;
  long failed = 0;        ///< sends the kernel refused (UdpSocket::SendTo false)
  bool stopped = false;   ///< `stop` ended it early
};

/// Sends each datagram of `plan` from `socket` to `to` at start + at / speed (speed > 0, finite,
/// else std::invalid_argument), never early; sleeps in slices of at most 50 ms so that `stop`,
/// when given and set (by a signal handler, say), ends the replay within one.
ReplayResult Replay(const ReplayPlan& plan, UdpSocket& socket, const Endpoint& to, double speed,
                    const std::atomic<bool>* stop = nullptr);

}  // namespace heliguard::live
