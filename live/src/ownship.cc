// The ownship from the autopilot's messages, or from a receiver's Ownship Report.
#include <heliguard/live/ownship.h>

#include <heliguard/common/validate.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "record_velocity.h"

namespace heliguard::live {

void OwnshipParams::Validate() const {
  common::RequirePositive("OwnshipParams", "stale_after", stale_after, "s");
  common::RequirePositive("OwnshipParams", "velocity_fresh_for", velocity_fresh_for, "s");
  common::RequirePositive("OwnshipParams", "wind_fresh_for", wind_fresh_for, "s");
  common::RequirePositive("OwnshipParams", "acceleration_window", acceleration_window, "s");
  if (reference) traffic::ValidateGeodetic(*reference, "OwnshipParams.reference");
}

OwnshipTracker::OwnshipTracker(const OwnshipParams& params) : params_(params) {
  params_.Validate();
  if (params_.reference) frame_.emplace(*params_.reference);
}

bool OwnshipTracker::Fix(const traffic::Geodetic& p, double now) {
  if (!traffic::GeodeticInRange(p)) return false;
  if (!frame_) frame_.emplace(p);
  if (!last_) last_.emplace();
  last_->fix_time = now;
  last_->position_ned = frame_->ToNed(p);
  ++fixes_;
  return true;
}

void OwnshipTracker::TakeVelocity(const Eigen::Vector3d& v, double t) {
  last_->velocity_ned = v;
  last_->velocity_time = t;
  const double dt = t - anchor_time_;
  if (!(dt >= 0.0 && dt <= params_.stale_after)) {
    // The first sample, one after a gap, or the clock gone back: nothing to difference from.
    anchor_time_ = t;
    anchor_velocity_ = v;
    last_->acceleration_ne.reset();
  } else if (dt >= params_.acceleration_window) {
    last_->acceleration_ne = Eigen::Vector2d((v - anchor_velocity_).head<2>() / dt);
    anchor_time_ = t;
    anchor_velocity_ = v;
  }
}

bool OwnshipTracker::OnGlobalPosition(const traffic::mavlink::GlobalPositionInt& m, double now) {
  if (last_boot_ms_ && m.time_boot_ms == *last_boot_ms_) return false;
  if (!Fix({m.lat_e7 * 1e-7, m.lon_e7 * 1e-7, m.alt_mm * 1e-3}, now)) return false;
  last_boot_ms_ = m.time_boot_ms;
  if (now - local_velocity_time_ > params_.velocity_fresh_for) {
    TakeVelocity(Eigen::Vector3d(m.vx_cms, m.vy_cms, m.vz_cms) * 1e-2, now);
  } else {
    TakeVelocity(local_velocity_, local_velocity_time_);
  }
  return true;
}

void OwnshipTracker::OnLocalPosition(const traffic::mavlink::LocalPositionNed& m, double now) {
  local_velocity_ = Eigen::Vector3d(m.vx, m.vy, m.vz);
  local_velocity_time_ = now;
  if (last_) TakeVelocity(local_velocity_, now);
}

void OwnshipTracker::OnAttitude(const traffic::mavlink::Attitude& m, double now) {
  attitude_ = Eigen::Vector3d(m.roll, m.pitch, m.yaw);
  attitude_time_ = now;
}

void OwnshipTracker::OnWind(const traffic::mavlink::WindCov& m, double now) {
  wind_ = Eigen::Vector2d(m.wind_x, m.wind_y);
  wind_time_ = now;
}

bool OwnshipTracker::OnOwnshipReport(const traffic::TrafficRecord& r, double now) {
  if (!r.altitude_m || !Fix({r.latitude_deg, r.longitude_deg, *r.altitude_m}, now)) return false;
  if (now - local_velocity_time_ <= params_.velocity_fresh_for) {
    TakeVelocity(local_velocity_, local_velocity_time_);
    return true;
  }
  // Without a speed and a track the horizontal velocity is not known: taken as 0.
  TakeVelocity(GroundVelocity(r).value_or(Eigen::Vector3d(0.0, 0.0, -r.vertical_rate_mps.value_or(0.0))), now);
  return true;
}

std::optional<OwnshipState> OwnshipTracker::At(double now) const {
  if (!last_ || !(now >= last_->fix_time && now - last_->fix_time <= params_.stale_after)) return std::nullopt;
  OwnshipState s = *last_;
  if (now - attitude_time_ <= params_.stale_after && now >= attitude_time_) s.attitude = attitude_;
  if (now - wind_time_ <= params_.wind_fresh_for && now >= wind_time_) s.wind_ne = wind_;
  return s;
}

}  // namespace heliguard::live
