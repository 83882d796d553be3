#include <heliguard/live/daa.h>

#include <heliguard/common/validate.h>
#include <heliguard/dynamics/quadrotor_state.h>
#include <heliguard/safety/mode_logic.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace heliguard::live {

void DaaParams::Validate() const {
  safety.Validate();
  quad.Validate();
  position.Validate();
  if (safety.track.latency_mode != safety::LatencyMode::kAddToReactionTime) {
    throw std::invalid_argument(
        "DaaParams.safety.track.latency_mode must be kAddToReactionTime: a live report's time of applicability is "
        "not known, so its age must be bounded by max_latency in the reaction time");
  }
  if (safety.checked_exit && !waypoint) {
    throw std::invalid_argument(
        "DaaParams.waypoint is required with safety.checked_exit: the exit check predicts the return to it");
  }
  if (waypoint) traffic::ValidateGeodetic(*waypoint, "DaaParams.waypoint");
  common::RequirePositive("DaaParams", "track_check_period", track_check_period, "s");
  common::RequireNonNegative("DaaParams", "gps_sigma", gps_sigma, "m");
  common::RequireInRange("DaaParams", "command_hold", command_hold, "s", 0.0, 1.0);
}

const char* ToString(DaaMode mode) { return mode == DaaMode::kSafety ? "safety" : "position"; }

DetectAndAvoid::DetectAndAvoid(const DaaParams& params, const OwnshipTracker& ownship, DaaLog* log)
    : params_((params.Validate(), params)),
      ownship_(ownship),
      log_(log),
      safety_(params.safety),
      max_force_(safety::MaxManeuverForce(params.quad)) {
  dropped_.reserve(kMaxTracks);
  outside_.reserve(kMaxTracks);
}

Eigen::Vector2d DetectAndAvoid::Force(const Eigen::Vector2d& ground_velocity) const {
  const safety::ManeuverForce f =
      safety::ManeuverForceFor(heading_, params_.safety.max_acceleration, params_.safety.compensate_drag,
                               params_.quad.translational_drag / params_.quad.mass, ground_velocity, wind_drag_,
                               max_force_);
  return f.acceleration * Eigen::Vector2d(std::cos(f.heading), std::sin(f.heading));
}

Eigen::Vector2d DetectAndAvoid::NetAcceleration(const Eigen::Vector2d& ground_velocity) const {
  // The drag of the air velocity is -(ct / m) v - wind_drag (wind_drag being -(ct / m) w).
  return Force(ground_velocity) - params_.quad.translational_drag / params_.quad.mass * ground_velocity - wind_drag_;
}

DaaEvent DetectAndAvoid::Event(DaaEvent::Kind kind, double t, std::uint32_t address) const {
  DaaEvent e;
  e.kind = kind;
  e.time = t;
  e.address = address;
  e.mode = mode_;
  return e;
}

safety::PutOff DetectAndAvoid::PutOffAt(const Eigen::Vector2d& fix) const {
  // Two fixes differ by 6 sigma sqrt(2) at most, all but surely (as the simulation's PutOffAt).
  return {fix, params_.track_check_period, 6.0 * std::sqrt(2.0) * params_.gps_sigma};
}

void DetectAndAvoid::OnReport(const dynamics::AdsbReport& report) {
  ++reports_;
  const std::optional<OwnshipState> own = ownship_.At(report.time_of_receipt);
  if (own) last_own_ = own;
  const Eigen::Vector2d vel = last_own_ ? Eigen::Vector2d(last_own_->velocity_ned.head<2>()) : Eigen::Vector2d::Zero();
  const Eigen::Vector2d fix = last_own_ ? Eigen::Vector2d(last_own_->position_ned.head<2>()) : Eigen::Vector2d::Zero();
  safety_.SetOwnAcceleration(OwnAcceleration(own, vel));
  const safety::ReportResult result = safety_.OnReport(report, vel, PutOffAt(fix));
  if (result.outside_envelope) Emit(Event(DaaEvent::Kind::kOutsideEnvelope, report.time_of_receipt, report.address));
}

double DetectAndAvoid::OwnAcceleration(const std::optional<OwnshipState>& own, const Eigen::Vector2d& vel) const {
  if (!own || !own->acceleration_ne) return std::numeric_limits<double>::infinity();
  const double measured = own->acceleration_ne->norm();
  return mode_ == DaaMode::kSafety ? std::max(measured, NetAcceleration(vel).norm()) : measured;
}

void DetectAndAvoid::TrackCheck(double t, const Eigen::Vector2d& fix, const Eigen::Vector2d& vel,
                                const OwnshipState& own) {
  dropped_.clear();
  outside_.clear();
  safety_.SetOwnAcceleration(OwnAcceleration(own, vel));
  safety_.DropStale(t, dropped_);
  safety_.Maintain(t, vel, PutOffAt(fix), &outside_);
  for (std::uint32_t a : dropped_) Emit(Event(DaaEvent::Kind::kTrackDropped, t, a));
  for (std::uint32_t a : outside_) Emit(Event(DaaEvent::Kind::kOutsideEnvelope, t, a));
}

void DetectAndAvoid::Begin(DaaEvent::Kind kind, double t, const Eigen::Vector2d& fix, const Eigen::Vector2d& vel,
                           const OwnshipState& own) {
  // At "conflict", the wind drag the autopilot's waypoint control was making up for: its wind
  // estimate's drag, -(ct / m) w (the hybrid controller takes its waypoint controller's learned
  // estimate); kept through a "retarget", as the simulation keeps it.
  if (kind == DaaEvent::Kind::kConflict) {
    wind_drag_ = own.wind_ne ? Eigen::Vector2d(-params_.quad.translational_drag / params_.quad.mass * *own.wind_ne)
                             : Eigen::Vector2d::Zero();
  }
  const safety::ManeuverStart start = safety::StartManeuver(safety_, t, fix, vel, params_.quad, wind_drag_);
  mode_ = DaaMode::kSafety;
  maneuver_start_ = t;
  heading_ = start.heading.heading;
  start_range_ = start.decision.range;
  exit_margin_ = -1.0;
  avoided_.reset();
  if (start.decision.intruder) avoided_ = safety_.track(*start.decision.intruder).address();
  if (avoided_) {
    safety_.Freeze(*avoided_);
  } else {
    safety_.Unfreeze();
  }
  retarget_margin_ = safety_.MarginExcept(avoided_.value_or(0), t, fix, vel);
  ++maneuvers_;
  DaaEvent e = Event(kind, t, avoided_.value_or(0));
  e.heading = heading_;
  e.closed_form_heading = start.decision.heading;
  e.heading_replaced = start.heading.replaced;
  e.range = start.decision.range;
  e.urgency = start.decision.urgency;
  e.own_fix = fix;
  e.own_velocity = vel;
  Emit(e);
}

void DetectAndAvoid::End(DaaEvent::Kind kind, double t, std::uint32_t address, double exit_margin) {
  mode_ = DaaMode::kPosition;
  safety_.Unfreeze();
  avoided_.reset();
  DaaEvent e = Event(kind, t, address);
  e.exit_margin = exit_margin;
  Emit(e);
}

void DetectAndAvoid::FillThreats(double t, const OwnshipState& own) {
  std::size_t n = 0;
  const Eigen::Vector2d v = own.velocity_ned.head<2>();
  const Eigen::Vector2d p = own.position_ned.head<2>() + (t - own.fix_time) * v;
  for (std::size_t i = 0; i < safety_.track_count() && n < threats_.size(); ++i) {
    const safety::IntruderTrack& track = safety_.track(i);
    if (!track.initialized() || safety_.guarded_set(i) == nullptr || !safety_.threat(i)) continue;
    // The closest approach of the straight lines, from now (0 when they are parting).
    const Eigen::Vector2d r = track.PositionAt(t) - p, w = track.velocity() - v;
    const double dz = track.AltitudeAt(t) - own.position_ned.z();
    const double dvz = track.vertical_rate() - own.velocity_ned.z();
    const double tca = w.squaredNorm() > 1e-12 ? std::max(-r.dot(w) / w.squaredNorm(), 0.0) : 0.0;
    Threat& threat = threats_[n++];
    threat.address = track.address();
    threat.time_to_closest_approach = tca;
    threat.horizontal_miss = (r + tca * w).norm();
    threat.vertical_miss = std::abs(dz + tca * dvz);
    const bool avoiding = mode_ == DaaMode::kSafety && avoided_ == track.address();
    threat.level = avoiding ? traffic::mavlink::ThreatLevel::kHigh : traffic::mavlink::ThreatLevel::kLow;
    threat.action = avoiding ? traffic::mavlink::CollisionAction::kMoveHorizontally
                             : traffic::mavlink::CollisionAction::kReport;
  }
  command_.threats = std::span<const Threat>(threats_.data(), n);
}

const DaaCommand& DetectAndAvoid::Update(double now) {
  command_.acceleration_ned.reset();
  const std::optional<OwnshipState> own = ownship_.At(now);
  if (!own) {
    command_.alert = true;
    command_.threats = {};
    if (!ownship_lost_) {
      ownship_lost_ = true;
      Emit(Event(DaaEvent::Kind::kOwnshipLost, now));
    }
    return command_;
  }
  command_.alert = false;
  if (ownship_lost_) {
    ownship_lost_ = false;
    Emit(Event(DaaEvent::Kind::kOwnshipRegained, now));
  }
  last_own_ = own;
  // The fix carried forward to now, as the simulation's fix moves with the vehicle (its error
  // held between fixes): at its velocity, and while maneuvering also with the maneuver's net
  // acceleration since the later of the fix and the maneuver's start (the force commanded less
  // the drag: with the compensation, a* along the heading), which the drag compensation's
  // force needs at 20 Hz from fixes at 5 Hz.
  Eigen::Vector2d vel = own->velocity_ned.head<2>();
  Eigen::Vector2d fix = own->position_ned.head<2>() + (now - own->fix_time) * vel;
  if (mode_ == DaaMode::kSafety) {
    const Eigen::Vector2d net = NetAcceleration(vel);
    // The velocity from its own time, the position from the fix's, the net acceleration from
    // the maneuver's start on: v(tau) = v(now) - net (now - max(tau, start)), integrated from
    // the fix's time T = now - t_fix ago, S = now - max(t_fix, start) of it accelerating.
    vel += std::max(now - std::max(own->velocity_time, maneuver_start_), 0.0) * net;
    const double T = now - own->fix_time, S = std::clamp(now - std::max(own->fix_time, maneuver_start_), 0.0, T);
    fix = own->position_ned.head<2>() + T * vel - (0.5 * S * S + S * (T - S)) * net;
  }
  // The waypoint in the ownship's frame (it exists once there is a fix; the frame is fixed then).
  if (params_.waypoint && !waypoint_ned_ && ownship_.frame()) {
    waypoint_ned_ = ownship_.frame()->ToNed(*params_.waypoint);
  }
  const double z = own->position_ned.z();
  const double wz = waypoint_ned_ ? waypoint_ned_->z() : z;
  safety_.SetOwnVertical({std::min(z, wz), std::max(z, wz), 0.0, std::nullopt});

  if (!next_track_check_ || now >= *next_track_check_) {
    TrackCheck(now, fix, vel, *own);
    // On the period's grid of the clock, as the simulation's periodic track check.
    next_track_check_ = params_.track_check_period * (std::floor(now / params_.track_check_period + 1e-9) + 1.0);
  }
  const bool new_fix = !last_fix_time_ || own->fix_time != *last_fix_time_;
  last_fix_time_ = own->fix_time;

  if (mode_ == DaaMode::kPosition) {
    if (safety_.Margin(now, fix, vel) <= 0.0) Begin(DaaEvent::Kind::kConflict, now, fix, vel, *own);
  } else {
    const double retarget = safety_.MarginExcept(avoided_.value_or(0), now, fix, vel);
    const bool crossed = retarget_margin_ > 0.0 && retarget <= 0.0;
    retarget_margin_ = retarget;
    if (crossed) Begin(DaaEvent::Kind::kRetarget, now, fix, vel, *own);
  }
  if (mode_ == DaaMode::kSafety) {
    const std::uint32_t address = avoided_.value_or(0);
    const bool track_left = !avoided_ || !safety_.FindTrack(*avoided_);
    const double rule = safety::ClearRule(safety_, avoided_, start_range_, now, fix, vel);
    if (params_.safety.checked_exit && new_fix) {
      exit_margin_ = -1.0;
      if (rule > 0.0) {
        // The return from this fix, with the force the attitude gives (or, without ATTITUDE,
        // the maneuver's own force, which the thrust is flying).
        Eigen::Vector2d force;
        if (own->attitude) {
          dynamics::QuadrotorState x = dynamics::QuadrotorState::Zero();
          dynamics::Attitude(x) = *own->attitude;
          force = control::HorizontalSpecificForce(x, params_.quad.gravity);
        } else {
          force = Force(vel);
        }
        // The waypoint control resumes with the wind drag it had (the paper's maneuver: from
        // zero, as the hybrid controller's does).
        const Eigen::Vector2d resume = params_.safety.compensate_drag ? wind_drag_ : Eigen::Vector2d::Zero();
        exit_margin_ = safety::ExitMargin(safety_, now, fix, vel, force, waypoint_ned_->head<2>(), resume,
                                          params_.quad, params_.position, prediction_);
      }
    }
    const double guard = params_.safety.checked_exit ? std::min(rule, exit_margin_) : rule;
    if (guard > 0.0) {
      End(track_left ? DaaEvent::Kind::kTrackLost : DaaEvent::Kind::kClear, now, address,
          params_.safety.checked_exit ? exit_margin_ : -1.0);
    }
  }
  if (mode_ == DaaMode::kSafety) {
    // For the middle of the command's hold: the velocity then, from the maneuver's net
    // acceleration.
    const Eigen::Vector2d f = Force(vel + 0.5 * params_.command_hold * NetAcceleration(vel));
    command_.acceleration_ned = Eigen::Vector3d(f.x(), f.y(), 0.0);
  }
  FillThreats(now, *own);
  return command_;
}

}  // namespace heliguard::live
