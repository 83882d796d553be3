#include <heliguard/sim/simulated_autopilot.h>

#include <heliguard/common/validate.h>
#include <heliguard/control/position_controller.h>
#include <heliguard/traffic/mavlink.h>
#include <heliguard/traffic/mavlink_autopilot.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::sim {
namespace {

namespace mav = traffic::mavlink;
constexpr double kPi = 3.141592653589793;

// The scenario with the cruise the hybrid controller flies (the envelope protection's cap).
Scenario Capped(Scenario s) {
  s.hybrid.control.position.cruise_speed = FlownCruise(s.hybrid);
  return s;
}

std::int32_t E7(double deg) { return static_cast<std::int32_t>(std::lround(deg * 1e7)); }
std::int16_t Cms(double mps) {
  return static_cast<std::int16_t>(std::clamp(std::lround(mps * 100.0), -32767L, 32767L));
}

}  // namespace

void SimulatedAutopilotParams::Validate() const {
  traffic::ValidateGeodetic(reference, "SimulatedAutopilotParams.reference");
  common::RequirePositive("SimulatedAutopilotParams", "attitude_rate", attitude_rate, "Hz");
  common::RequirePositive("SimulatedAutopilotParams", "heartbeat_period", heartbeat_period, "s");
  common::RequirePositive("SimulatedAutopilotParams", "setpoint_timeout", setpoint_timeout, "s");
}

SimulatedAutopilot::SimulatedAutopilot(const Scenario& scenario, const SimulatedAutopilotParams& params,
                                       live::DatagramSink& out)
    : scenario_(Capped(scenario)),
      params_((params.Validate(), params)),
      out_(out),
      frame_(params.reference),
      vehicle_(scenario_.hybrid.quad, scenario_.hybrid.control, scenario_.hybrid.step,
               std::make_shared<dynamics::ConstantWind>(scenario_.wind_ned)),
      attitude_law_(scenario_.hybrid.safety),
      truth_(scenario_.Intruders()) {
  vehicle_.Reset(StartState(scenario_), 0.0);
  vehicle_.SetWaypoint(scenario_.waypoint_ned);
  reports_ = HeardReports(scenario_, truth_);
  std::stable_sort(reports_.begin(), reports_.end(), [](const dynamics::AdsbReport& a, const dynamics::AdsbReport& b) {
    return a.time_of_receipt < b.time_of_receipt;
  });
  Measure(0.0);
}

void SimulatedAutopilot::Send(std::size_t length) { out_.Send(std::span(frame_bytes_).first(length)); }

void SimulatedAutopilot::SendDue(double t) {
  const dynamics::QuadrotorState& x = vehicle_.state();
  const mav::FrameHeader header{0, params_.system_id, mav::kComponentAutopilot};
  const auto next = [&] {
    mav::FrameHeader h = header;
    h.sequence = sequence_++;
    return h;
  };
  const auto boot_ms = static_cast<std::uint32_t>(std::lround(t * 1e3)) + 1;
  constexpr double kSlack = 1e-9;
  while (static_cast<double>(next_heartbeat_) * params_.heartbeat_period <= t + kSlack) {
    mav::Heartbeat h;
    h.type = mav::kTypeQuadrotor;
    h.autopilot = 12;  // MAV_AUTOPILOT_PX4
    h.base_mode = 0x80 | 0x01;  // armed, custom mode
    h.system_status = mav::kStateActive;
    Send(mav::Encode(h, next(), frame_bytes_));
    ++next_heartbeat_;
  }
  const double position_period = 1.0 / scenario_.hybrid.gps_rate;
  while (static_cast<double>(next_position_) * position_period <= t + kSlack) {
    const Eigen::Vector3d p = dynamics::Position(x), v = dynamics::Velocity(x);
    const traffic::Geodetic g = frame_.ToGeodetic(p);
    mav::GlobalPositionInt m;
    m.time_boot_ms = boot_ms;
    m.lat_e7 = E7(g.latitude_deg);
    m.lon_e7 = E7(g.longitude_deg);
    m.alt_mm = static_cast<std::int32_t>(std::lround(g.height_m * 1e3));
    m.relative_alt_mm = static_cast<std::int32_t>(std::lround(-p.z() * 1e3));
    m.vx_cms = Cms(v.x());
    m.vy_cms = Cms(v.y());
    m.vz_cms = Cms(v.z());
    Send(mav::Encode(m, next(), frame_bytes_));
    // The wind the waypoint controller's learned drag stands for (its estimate is -(ct/m) w):
    // what an autopilot's estimator would say, here the one the hybrid controller's maneuver
    // takes at activation.
    const double drag_per_mass = scenario_.hybrid.quad.translational_drag / scenario_.hybrid.quad.mass;
    if (drag_per_mass > 0.0) {
      const Eigen::Vector2d wind = -vehicle_.controller().disturbance_estimate() / drag_per_mass;
      mav::WindCov w;
      w.time_usec = static_cast<std::uint64_t>(boot_ms) * 1000;
      w.wind_x = static_cast<float>(wind.x());
      w.wind_y = static_cast<float>(wind.y());
      w.wind_alt = static_cast<float>(g.height_m);
      Send(mav::Encode(w, next(), frame_bytes_));
    }
    ++next_position_;
  }
  while (static_cast<double>(next_attitude_) / params_.attitude_rate <= t + kSlack) {
    // LOCAL_POSITION_NED with ATTITUDE, as PX4 streams both to a companion (its estimator's
    // velocity, faster than the GNSS fixes).
    const Eigen::Vector3d p = dynamics::Position(x), v = dynamics::Velocity(x);
    mav::LocalPositionNed l;
    l.time_boot_ms = boot_ms;
    l.x = static_cast<float>(p.x());
    l.y = static_cast<float>(p.y());
    l.z = static_cast<float>(p.z());
    l.vx = static_cast<float>(v.x());
    l.vy = static_cast<float>(v.y());
    l.vz = static_cast<float>(v.z());
    Send(mav::Encode(l, next(), frame_bytes_));
    const Eigen::Vector3d a = dynamics::Attitude(x);
    mav::Attitude m;
    m.time_boot_ms = boot_ms;
    m.roll = static_cast<float>(a.x());
    m.pitch = static_cast<float>(a.y());
    m.yaw = static_cast<float>(std::remainder(a.z(), 2.0 * kPi));
    Send(mav::Encode(m, next(), frame_bytes_));
    ++next_attitude_;
  }
  for (; next_report_ < reports_.size() && reports_[next_report_].time_of_receipt <= t + kSlack; ++next_report_) {
    const dynamics::AdsbReport& r = reports_[next_report_];
    const traffic::Geodetic g = frame_.ToGeodetic(r.position_ned);
    traffic::TrafficRecord rec;
    rec.address = r.address;
    rec.callsign = r.callsign.data();
    rec.latitude_deg = g.latitude_deg;
    rec.longitude_deg = g.longitude_deg;
    rec.altitude_m = g.height_m;
    rec.pressure_altitude = r.pressure_altitude;
    rec.ground_speed_mps = r.velocity_ned.head<2>().norm();
    double track = std::atan2(r.velocity_ned.y(), r.velocity_ned.x()) * 180.0 / kPi;
    if (track < 0.0) track += 360.0;
    rec.track_deg = std::min(track, 359.99);
    rec.vertical_rate_mps = -r.velocity_ned.z();
    rec.emitter_category = r.emitter_category;
    mav::AdsbVehicle v = mav::FromRecord(rec);
    v.sequence = sequence_++;
    v.system_id = params_.system_id;
    v.component_id = mav::kComponentAutopilot;
    Send(mav::Encode(v, frame_bytes_));
    ++reports_sent_;
  }
}

void SimulatedAutopilot::OnDatagram(std::span<const std::uint8_t> datagram) {
  traffic::SkipCounts skipped;
  mav::DatagramReader reader(datagram);
  while (const std::optional<mav::FrameView> f = reader.Next(skipped)) {
    traffic::SkipReason reason{};
    const std::optional<mav::SetPositionTargetLocalNed> s =
        f->id == mav::kSetPositionTargetLocalNedId ? mav::DecodeSetPositionTargetLocalNed(f->payload, reason)
                                                   : std::nullopt;
    if (!s || s->target_system != params_.system_id || s->type_mask != mav::kAccelerationOnly) {
      ++other_frames_;
      continue;
    }
    ++setpoints_;
    force_ = Eigen::Vector2d(s->afx, s->afy);
    last_setpoint_ = time();
    if (!maneuvering_) {
      maneuvering_ = true;
      z_hold_ = dynamics::Position(state()).z();
      learned_drag_ = vehicle_.controller().disturbance_estimate();
      maneuvers_.push_back({time(), -1.0, std::atan2(force_.y(), force_.x()), learned_drag_});
    }
  }
}

void SimulatedAutopilot::Measure(double t) {
  const Eigen::Vector3d p = dynamics::Position(state());
  for (const IntruderTruth& h : truth_) {
    if (!h.motion->Covers(t)) continue;
    const double d = (p - h.motion->StateAt(t).position_ned).head<2>().norm();
    if (d < min_separation_) {
      min_separation_ = d;
      min_separation_time_ = t;
    }
  }
  if (arrival_time_ < 0.0 && Arrived(p, dynamics::Velocity(state()), scenario_.waypoint_ned)) arrival_time_ = t;
}

void SimulatedAutopilot::AdvanceTo(double t) {
  const double period = vehicle_.controller().period();
  while (time() < t - 0.1 * vehicle_.step()) {
    const double now = time();
    SendDue(now);
    if (maneuvering_ && now - last_setpoint_ > params_.setpoint_timeout) {
      maneuvering_ = false;
      maneuvers_.back().end = now;
      vehicle_.ResumeWaypoint(scenario_.hybrid.safety.compensate_drag ? learned_drag_ : Eigen::Vector2d::Zero());
    }
    if (maneuvering_) {
      // The force through the tilt inverse, as the safety mode's law does it at each tick.
      const dynamics::QuadrotorState& x = state();
      const control::AttitudeReference ref =
          attitude_law_.AttitudeFor(std::atan2(force_.y(), force_.x()), force_.norm(), x[dynamics::kAttitudeIndex + 2],
                                    vehicle_.controller().target_yaw(), scenario_.hybrid.safety.compensate_drag);
      vehicle_.HoldAttitudeAtAltitude(ref, z_hold_);
    }
    // To the next controller tick (the command above is what it runs), or to t.
    const double tick = (std::floor(now / period + 1e-6) + 1.0) * period;
    vehicle_.AdvanceTo(std::min(t, tick));
    Measure(time());
  }
  // What falls due at t goes now, before whoever drives the clock looks at time t.
  SendDue(time());
}

}  // namespace heliguard::sim
