// The detect-and-avoid service: one loop on a monotonic clock that hears traffic and the
// autopilot over UDP, runs DetectAndAvoid, commands the autopilot, and writes a JSON-lines log of
// every mode change, fail-safe and, each status period, what it has counted.
#pragma once

#include <heliguard/live/autopilot_link.h>
#include <heliguard/live/daa.h>
#include <heliguard/live/inputs.h>
#include <heliguard/live/outputs.h>
#include <heliguard/live/ownship.h>
#include <heliguard/live/udp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <optional>
#include <vector>

namespace heliguard::live {

struct ServiceParams {
  DaaParams daa;
  OwnshipParams ownship;
  AutopilotLinkParams link;
  OutputParams output;
  /// Where GDL90 arrives (a Stratux or a ping broadcasts to port 4000), shared with other
  /// listeners; empty: no receiver.
  std::optional<Endpoint> gdl90_listen = Endpoint{0, 4000};
  /// Where the autopilot's MAVLink arrives (its HEARTBEAT, position, attitude, ADSB_VEHICLE).
  Endpoint mavlink_listen{0, 14550};
  /// Where the service's MAVLink goes (the autopilot's, or a router's, UDP port).
  Endpoint autopilot{0x7F000001u, 14555};
  /// The ownship's ICAO address: its own transponder's reports are not traffic.
  std::optional<std::uint32_t> own_address;
  /// s between decisions when no traffic arrives (each traffic datagram is decided at once). > 0.
  double tick_period = 0.02;
  /// s between status lines in the log. > 0.
  double status_period = 1.0;
  /// Datagrams taken from one socket before the loop decides again: a flood cannot stall it. > 0.
  int max_datagrams_per_wake = 64;
  /// The service's clock runs this many times faster than the monotonic clock, > 0: 1 on a
  /// drone; more for a closed loop or a replay run faster than real time (every party on the
  /// loop at the same factor).
  double time_scale = 1.0;
  /// Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

/// Latency samples, s, in a ring of fixed capacity (the newest kept).
class LatencyRing {
 public:
  static constexpr std::size_t kCapacity = 1 << 14;
  void Add(double s) {
    samples_[next_ % kCapacity] = s;
    ++next_;
  }
  std::size_t size() const { return next_ < kCapacity ? next_ : kCapacity; }
  /// The samples held, oldest first (allocates).
  std::vector<double> Values() const;

 private:
  std::array<double, kCapacity> samples_{};
  std::size_t next_ = 0;
};

/// The q-quantile (q in [0, 1], clamped) of `values` by nearest rank: the smallest value with at
/// least a fraction q of them at or below it; 0 without values.
double NearestRankQuantile(std::vector<double> values, double q);

struct ServiceCounts {
  long decisions = 0;
  long truncated_datagrams = 0;  ///< longer than the receive buffer: dropped
  long autopilot_losses = 0;     ///< times its heartbeat was lost
};

/// Writes DaaEvents and the service's own lines as JSON, one object per line, flushed at once
/// (events are rare; a crash or a power cut loses nothing already decided).
class JsonLinesLog final : public DaaLog {
 public:
  /// `out` (not owned) may be null: nothing is written.
  explicit JsonLinesLog(std::FILE* out) : out_(out) {}
  void OnEvent(const DaaEvent& event) override;
  /// {"t":..,"event":"<event>"<fields>}: `fields` is JSON text that starts with a comma, or empty.
  void Line(double t, const char* event, const char* fields);
  void Flush();

 private:
  std::FILE* out_;
};

/// The service's work without its sockets: datagrams in, decisions, the autopilot's messages
/// out to a sink, the log; on a clock the caller passes in (the monotonic clock in Service, a
/// simulation's in a closed loop on one clock). Nothing allocates per datagram (the decoders
/// decode in place) or per decision, once the tracks and sets are built.
class ServiceCore {
 public:
  /// `autopilot` and `log` (not owned; `log` may be null) must outlive this. `clock` (may be
  /// empty) reads the time at which a decision ends, for the latencies; empty: the time passed
  /// in. Throws std::invalid_argument for invalid `params`.
  ServiceCore(const ServiceParams& params, DatagramSink& autopilot, std::FILE* log,
              std::function<double()> clock = {});

  /// A datagram received at `now` (s) on the GDL90 port or the MAVLink one; one that held
  /// traffic is decided on at once, so that its latency is its own.
  void OnDatagram(std::span<const std::uint8_t> datagram, bool gdl90, double now);
  /// A datagram longer than the receive buffer (dropped).
  void OnTruncated() { ++counts_.truncated_datagrams; }
  /// Decides when the tick is due, and writes the status line when it is due.
  void Tick(double now);
  /// When Tick() next has something to do, s.
  double next_due() const { return std::min(next_tick_, next_status_); }
  /// The final status and a "stopped" line, the log flushed.
  void Stop(double now);
  /// Also tells `observer` (not owned; null: none) of every DaaEvent, after the log.
  void SetEventObserver(DaaLog* observer) { events_.observer = observer; }
  /// A line of the service's own in the log (JsonLinesLog::Line).
  void LogLine(double t, const char* event, const char* fields) { log_.Line(t, event, fields); }

  const DetectAndAvoid& daa() const { return daa_; }
  const OwnshipTracker& ownship() const { return ownship_; }
  const InputCounts& inputs() const { return dispatcher_.counts(); }
  const OutputCounts& outputs() const { return output_.counts(); }
  const AutopilotLink& autopilot_link() const { return link_; }
  const ServiceCounts& counts() const { return counts_; }
  /// From a traffic datagram's receipt to the end of the decision it led to, s.
  const LatencyRing& decision_latency() const { return decision_latency_; }
  /// From the decision to the setpoint it led to on the wire, s (while avoiding).
  const LatencyRing& setpoint_latency() const { return setpoint_latency_; }
  /// When each decision on a traffic datagram ended, s of the clock (for a sender on the same
  /// clock to measure from its send).
  const LatencyRing& traffic_decided_at() const { return traffic_decided_at_; }

 private:
  void Decide(double now, bool traffic);
  void Status(double now);
  double Clock(double now) const { return clock_ ? clock_() : now; }

  // The log, and an observer after it.
  struct Events final : DaaLog {
    explicit Events(JsonLinesLog& l) : log(l) {}
    void OnEvent(const DaaEvent& e) override {
      log.OnEvent(e);
      if (observer) observer->OnEvent(e);
    }
    JsonLinesLog& log;
    DaaLog* observer = nullptr;
  };

  ServiceParams params_;
  std::function<double()> clock_;
  JsonLinesLog log_;
  Events events_{log_};
  OwnshipTracker ownship_;
  AutopilotLink link_;
  DetectAndAvoid daa_;
  InputDispatcher dispatcher_;
  AutopilotOutput output_;
  ServiceCounts counts_;
  LatencyRing decision_latency_, setpoint_latency_, traffic_decided_at_;
  double next_tick_ = 0.0, next_status_ = 0.0;
  bool autopilot_alive_ = false;
};

/// The service on its sockets and the monotonic clock. Binds its sockets at construction
/// (std::system_error naming the endpoint); Run() is its loop.
class Service {
 public:
  static constexpr std::size_t kDatagramCapacity = 2048;

  /// `log` (not owned, may be null) receives the JSON lines. Throws std::invalid_argument for
  /// invalid `params`, std::system_error when a socket cannot be bound.
  Service(const ServiceParams& params, std::FILE* log);

  /// Runs until `stop` is set (a SIGINT or SIGTERM handler sets it; the wait ends early on a
  /// signal) or, when given, `duration` s of the service's clock have passed; then writes the
  /// final status and a "stopped" line and flushes the log.
  void Run(const std::atomic<bool>& stop, std::optional<double> duration = std::nullopt);

  /// The service's clock: s since construction, times ServiceParams::time_scale.
  double Now() const;
  Endpoint gdl90_local() const { return gdl90_ ? gdl90_->local() : Endpoint{}; }
  Endpoint mavlink_local() const { return mavlink_.local(); }
  const ServiceCore& core() const { return core_; }
  /// ServiceCore::SetEventObserver: called on the thread that runs Run().
  void SetEventObserver(live::DaaLog* observer) { core_.SetEventObserver(observer); }

  const DetectAndAvoid& daa() const { return core_.daa(); }
  const InputCounts& inputs() const { return core_.inputs(); }
  const OutputCounts& outputs() const { return core_.outputs(); }
  const AutopilotLink& autopilot_link() const { return core_.autopilot_link(); }
  const ServiceCounts& counts() const { return core_.counts(); }

 private:
  void Drain(UdpSocket& socket, bool gdl90);

  ServiceParams params_;
  std::chrono::steady_clock::time_point start_;
  std::optional<UdpSocket> gdl90_;
  UdpSocket mavlink_;
  UdpSink sink_;
  ServiceCore core_;
  std::array<std::uint8_t, kDatagramCapacity> buffer_{};
};

}  // namespace heliguard::live
