#include <heliguard/live/service.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::live {
namespace {

constexpr double kDeg = 180.0 / 3.141592653589793;

const char* EventName(DaaEvent::Kind kind) {
  switch (kind) {
    case DaaEvent::Kind::kConflict: return "conflict";
    case DaaEvent::Kind::kRetarget: return "retarget";
    case DaaEvent::Kind::kClear: return "clear";
    case DaaEvent::Kind::kTrackLost: return "clear_track_dropped";
    case DaaEvent::Kind::kTrackDropped: return "track_dropped";
    case DaaEvent::Kind::kOutsideEnvelope: return "outside_envelope";
    case DaaEvent::Kind::kOwnshipLost: return "ownship_lost";
    case DaaEvent::Kind::kOwnshipRegained: return "ownship_regained";
  }
  return "unknown";
}

// The logic's parameters with the hold of its commands: the setpoint period.
DaaParams WithCommandHold(DaaParams p, double setpoint_period) {
  p.command_hold = setpoint_period;
  return p;
}

}  // namespace

void ServiceParams::Validate() const {
  daa.Validate();
  ownship.Validate();
  link.Validate();
  output.Validate();
  common::RequirePositive("ServiceParams", "tick_period", tick_period, "s");
  common::RequirePositive("ServiceParams", "status_period", status_period, "s");
  common::RequirePositive("ServiceParams", "time_scale", time_scale, "");
  if (max_datagrams_per_wake <= 0) {
    throw std::invalid_argument("ServiceParams.max_datagrams_per_wake = " + std::to_string(max_datagrams_per_wake) +
                                " is out of range: > 0");
  }
  if (gdl90_listen && gdl90_listen->port != 0 && gdl90_listen->port == mavlink_listen.port) {
    throw std::invalid_argument("ServiceParams.gdl90_listen and mavlink_listen share port " +
                                std::to_string(mavlink_listen.port) + ": each stream needs its own");
  }
  if (autopilot.port == 0) throw std::invalid_argument("ServiceParams.autopilot: port 0 is not a destination");
}

double NearestRankQuantile(std::vector<double> values, double q) {
  const std::size_t n = values.size();
  if (n == 0) return 0.0;
  const double rank = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n));
  const std::size_t k = rank < 1.0 ? 0 : std::min(n - 1, static_cast<std::size_t>(rank) - 1);
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

std::vector<double> LatencyRing::Values() const {
  std::vector<double> v;
  v.reserve(size());
  const std::size_t first = next_ < kCapacity ? 0 : next_ % kCapacity;
  for (std::size_t i = 0; i < size(); ++i) v.push_back(samples_[(first + i) % kCapacity]);
  return v;
}

void JsonLinesLog::Line(double t, const char* event, const char* fields) {
  if (!out_) return;
  std::fprintf(out_, "{\"t\":%.6f,\"event\":\"%s\"%s}\n", t, event, fields);
  std::fflush(out_);
}

void JsonLinesLog::Flush() {
  if (out_) std::fflush(out_);
}

void JsonLinesLog::OnEvent(const DaaEvent& e) {
  char fields[512];
  int n = std::snprintf(fields, sizeof fields, ",\"mode\":\"%s\"", ToString(e.mode));
  if (e.address != 0 || e.kind == DaaEvent::Kind::kConflict || e.kind == DaaEvent::Kind::kRetarget) {
    n += std::snprintf(fields + n, sizeof fields - static_cast<std::size_t>(n), ",\"intruder\":\"%06X\"",
                       static_cast<unsigned>(e.address));
  }
  if (e.kind == DaaEvent::Kind::kConflict || e.kind == DaaEvent::Kind::kRetarget) {
    std::snprintf(fields + n, sizeof fields - static_cast<std::size_t>(n),
                  ",\"heading_deg\":%.2f,\"eq6_heading_deg\":%.2f,\"heading_replaced\":%s,\"range_m\":%.2f,"
                  "\"urgency_s\":%.3f,\"own_fix_ne_m\":[%.2f,%.2f],\"own_velocity_ne_mps\":[%.2f,%.2f]",
                  e.heading * kDeg, e.closed_form_heading * kDeg, e.heading_replaced ? "true" : "false", e.range,
                  std::isfinite(e.urgency) ? e.urgency : -1.0, e.own_fix.x(), e.own_fix.y(), e.own_velocity.x(),
                  e.own_velocity.y());
  } else if (e.kind == DaaEvent::Kind::kClear || e.kind == DaaEvent::Kind::kTrackLost) {
    std::snprintf(fields + n, sizeof fields - static_cast<std::size_t>(n), ",\"exit_margin_m\":%.2f", e.exit_margin);
  }
  Line(e.time, EventName(e.kind), fields);
}

ServiceCore::ServiceCore(const ServiceParams& params, DatagramSink& autopilot, std::FILE* log,
                         std::function<double()> clock)
    : params_((params.Validate(), params)),
      clock_(std::move(clock)),
      log_(log),
      ownship_(params.ownship),
      link_(params.link),
      daa_(WithCommandHold(params.daa, params.output.setpoint_period), ownship_, &events_),
      dispatcher_(ownship_, link_, daa_, params.own_address),
      output_(params.output, autopilot) {}

void ServiceCore::OnDatagram(std::span<const std::uint8_t> datagram, bool gdl90, double now) {
  const long before = dispatcher_.counts().reports;
  if (gdl90) {
    dispatcher_.OnGdl90(datagram, now);
  } else {
    dispatcher_.OnMavlink(datagram, now);
  }
  if (dispatcher_.counts().reports != before) Decide(now, true);
}

void ServiceCore::Tick(double now) {
  if (now >= next_tick_) Decide(now, false);
  if (now >= next_status_) Status(now);
}

void ServiceCore::Decide(double now, bool traffic) {
  const DaaCommand& command = daa_.Update(now);
  ++counts_.decisions;
  const double decided = Clock(now);
  if (traffic) {
    decision_latency_.Add(decided - now);
    traffic_decided_at_.Add(decided);
  }
  const long setpoints = output_.counts().setpoints;
  const auto ms = static_cast<std::uint32_t>(std::llround(now * 1e3));
  output_.Update(now, command.threats, command.acceleration_ned, command.alert, link_, ms);
  if (output_.counts().setpoints != setpoints) setpoint_latency_.Add(Clock(now) - decided);
  const bool alive = link_.alive(now);
  if (alive != autopilot_alive_) {
    autopilot_alive_ = alive;
    if (!alive) ++counts_.autopilot_losses;
    char fields[96];
    std::snprintf(fields, sizeof fields, ",\"mode\":\"%s\",\"system\":%d", ToString(daa_.mode()),
                  link_.system_id() ? static_cast<int>(*link_.system_id()) : -1);
    // Lost: the service keeps deciding and reporting, and commands nothing (no one to command).
    log_.Line(now, alive ? "autopilot_heard" : "autopilot_lost", fields);
  }
  // On the tick's grid of the clock, so that decisions meet the track checks (a multiple).
  next_tick_ = params_.tick_period * (std::floor(now / params_.tick_period + 1e-9) + 1.0);
}

void ServiceCore::Status(double now) {
  const InputCounts& in = dispatcher_.counts();
  const OutputCounts& out = output_.counts();
  char fields[640];
  std::snprintf(fields, sizeof fields,
                ",\"mode\":\"%s\",\"tracks\":%zu,\"maneuvers\":%ld,\"gdl90_datagrams\":%ld,\"mavlink_datagrams\":%ld,"
                "\"datagrams_without_frame\":%ld,\"truncated_datagrams\":%ld,\"skipped\":%ld,\"reports\":%ld,"
                "\"ownship_fixes\":%ld,\"before_ownship\":%ld,\"without_velocity\":%ld,\"own_address\":%ld,"
                "\"heartbeats_sent\":%ld,\"collisions_sent\":%ld,\"setpoints_sent\":%ld,\"setpoints_withheld\":%ld,"
                "\"send_failures\":%ld,\"autopilot\":%s,\"ownship\":%s",
                ToString(daa_.mode()), daa_.safety().track_count(), daa_.maneuvers(), in.gdl90_datagrams,
                in.mavlink_datagrams, in.datagrams_without_frame, counts_.truncated_datagrams, in.skipped.total(),
                in.reports, in.ownship_fixes, in.before_ownship, in.without_velocity, in.own_address, out.heartbeats,
                out.collisions, out.setpoints, out.setpoints_withheld, out.send_failures,
                link_.alive(now) ? "true" : "false", ownship_.At(now) ? "true" : "false");
  log_.Line(now, "status", fields);
  next_status_ = now + params_.status_period;
}

void ServiceCore::Stop(double now) {
  Status(now);
  log_.Line(now, "stopped", "");
  log_.Flush();
}

Service::Service(const ServiceParams& params, std::FILE* log)
    : params_((params.Validate(), params)),
      start_(std::chrono::steady_clock::now()),
      gdl90_(params.gdl90_listen ? std::optional<UdpSocket>(UdpSocket::Bind(*params.gdl90_listen, true))
                                 : std::nullopt),
      mavlink_(UdpSocket::Bind(params.mavlink_listen)),
      sink_(mavlink_, params.autopilot),
      core_(params, sink_, log, [this] { return Now(); }) {
  char fields[256];
  std::snprintf(fields, sizeof fields, ",\"gdl90\":\"%s\",\"mavlink\":\"%s\",\"autopilot\":\"%s\",\"time_scale\":%g",
                gdl90_ ? gdl90_->local().ToString().c_str() : "", mavlink_.local().ToString().c_str(),
                params_.autopilot.ToString().c_str(), params_.time_scale);
  core_.LogLine(0.0, "started", fields);
}

double Service::Now() const {
  return params_.time_scale * std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Service::Drain(UdpSocket& socket, bool gdl90) {
  for (int i = 0; i < params_.max_datagrams_per_wake; ++i) {
    const std::optional<UdpSocket::Received> r = socket.Receive(buffer_);
    if (!r) return;
    if (r->truncated) {
      core_.OnTruncated();
      continue;
    }
    core_.OnDatagram(std::span<const std::uint8_t>(buffer_.data(), r->size), gdl90, Now());
  }
}

void Service::Run(const std::atomic<bool>& stop, std::optional<double> duration) {
  std::array<UdpSocket*, 2> sockets{&mavlink_, gdl90_ ? &*gdl90_ : nullptr};
  const std::size_t count = gdl90_ ? 2 : 1;
  std::array<bool, 2> ready{};
  const double end = duration ? Now() + *duration : 0.0;
  while (!stop.load(std::memory_order_relaxed)) {
    double now = Now();
    if (duration && now >= end) break;
    double wait = std::max(0.0, core_.next_due() - now);
    if (duration) wait = std::min(wait, std::max(0.0, end - now));
    // The wait in the monotonic clock's milliseconds, rounded up (so a due tick is not spun on).
    WaitReadable(std::span<UdpSocket* const>(sockets.data(), count),
                 std::chrono::milliseconds(static_cast<long>(std::ceil(wait / params_.time_scale * 1e3))),
                 std::span<bool>(ready.data(), count));
    if (ready[0]) Drain(mavlink_, false);
    if (count == 2 && ready[1]) Drain(*gdl90_, true);
    core_.Tick(Now());
  }
  core_.Stop(Now());
}

}  // namespace heliguard::live
