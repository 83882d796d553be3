// The service's messages to the autopilot, each at its rate.
#include <heliguard/live/outputs.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::live {

namespace mav = traffic::mavlink;

namespace {

// A period has passed since `last`, to within a microsecond (a caller ticking at the period's
// multiples must not lose a tick to the rounding of their differences).
constexpr double kSlack = 1e-6;
bool Due(const std::optional<double>& last, double now, double period) {
  return !last || now - *last >= period - kSlack;
}

}  // namespace

void OutputParams::Validate() const {
  common::RequirePositive("OutputParams", "heartbeat_period", heartbeat_period, "s");
  common::RequirePositive("OutputParams", "setpoint_period", setpoint_period, "s");
  common::RequirePositive("OutputParams", "collision_period", collision_period, "s");
}

AutopilotOutput::AutopilotOutput(const OutputParams& params, DatagramSink& sink)
    : params_((params.Validate(), params)), sink_(sink) {}

AutopilotOutput::AutopilotOutput(const OutputParams& params, UdpSocket& socket, const Endpoint& autopilot)
    : params_((params.Validate(), params)), udp_(std::in_place, socket, autopilot), sink_(*udp_) {}

void AutopilotOutput::Send(std::size_t length) {
  if (!sink_.Send(std::span(frame_).first(length))) ++counts_.send_failures;
}

void AutopilotOutput::Update(double now, std::span<const Threat> threats,
                             const std::optional<Eigen::Vector3d>& acceleration_ned, bool alert,
                             const AutopilotLink& link, std::uint32_t time_boot_ms) {
  const mav::FrameHeader header{0, params_.system_id, params_.component_id};
  auto next = [&] {
    mav::FrameHeader h = header;
    h.sequence = sequence_++;
    return h;
  };
  if (Due(last_heartbeat_, now, params_.heartbeat_period)) {
    mav::Heartbeat h;
    h.system_status = alert ? mav::kStateCritical : mav::kStateActive;
    Send(mav::Encode(h, next(), frame_));
    ++counts_.heartbeats;
    last_heartbeat_ = now;
  }

  // Threats: each reported at its period, or at once when its level or action changes. The
  // table keeps the threats of this update (a threat gone is forgotten, and reported afresh if
  // it comes back).
  std::array<Reported, kMaxThreats> kept{};
  std::size_t n = 0;
  for (const Threat& t : threats) {
    if (n == kMaxThreats) {
      ++counts_.threats_over_capacity;
      continue;
    }
    const auto was = std::find_if(reported_.begin(), reported_.end(),
                                  [&](const Reported& r) { return r.used && r.address == t.address; });
    Reported r = was != reported_.end() ? *was : Reported{};
    if (!r.used || r.level != t.level || r.action != t.action || Due(r.time, now, params_.collision_period)) {
      mav::Collision c;
      c.id = t.address;
      c.src = mav::CollisionSource::kAdsb;
      c.time_to_minimum_delta = static_cast<float>(t.time_to_closest_approach);
      c.horizontal_minimum_delta = static_cast<float>(t.horizontal_miss);
      c.altitude_minimum_delta = static_cast<float>(t.vertical_miss);
      c.threat_level = t.level;
      c.action = t.action;
      Send(mav::Encode(c, next(), frame_));
      ++counts_.collisions;
      r = {t.address, now, t.level, t.action, true};
    }
    kept[n++] = r;
  }
  reported_ = kept;

  if (!acceleration_ned) {
    last_setpoint_.reset();  // the next maneuver's first setpoint goes at once
    return;
  }
  if (!Due(last_setpoint_, now, params_.setpoint_period)) return;
  last_setpoint_ = now;
  if (!link.alive(now) || !link.system_id()) {
    ++counts_.setpoints_withheld;
    return;
  }
  mav::SetPositionTargetLocalNed s;
  s.time_boot_ms = time_boot_ms;
  s.afx = static_cast<float>(acceleration_ned->x());
  s.afy = static_cast<float>(acceleration_ned->y());
  s.afz = static_cast<float>(acceleration_ned->z());
  s.target_system = *link.system_id();
  s.target_component = link.component_id();
  Send(mav::Encode(s, next(), frame_));
  ++counts_.setpoints;
}

}  // namespace heliguard::live
