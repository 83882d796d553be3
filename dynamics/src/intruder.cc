// Constant-velocity and recorded intruders.
#include <heliguard/dynamics/intruder.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <heliguard/common/validate.h>

namespace heliguard::dynamics {

ConstantVelocityIntruder::ConstantVelocityIntruder(const Eigen::Vector3d& position_ned_at_t0,
                                                   const Eigen::Vector3d& velocity_ned, double t0)
    : p0_(position_ned_at_t0), v_(velocity_ned), t0_(t0) {
  for (int i = 0; i < 3; ++i) {
    common::RequireFinite("ConstantVelocityIntruder", "position_ned", p0_[i], "m");
    common::RequireFinite("ConstantVelocityIntruder", "velocity_ned", v_[i], "m/s");
  }
  common::RequireFinite("ConstantVelocityIntruder", "t0", t0_, "s");
}

ConstantVelocityIntruder ConstantVelocityIntruder::FromHeading(
    const Eigen::Vector3d& position_ned_at_t0, double heading, double ground_speed, double t0) {
  common::RequireFinite("ConstantVelocityIntruder", "heading", heading, "rad");
  common::RequireNonNegative("ConstantVelocityIntruder", "ground_speed", ground_speed, "m/s");
  return ConstantVelocityIntruder(
      position_ned_at_t0,
      Eigen::Vector3d(ground_speed * std::cos(heading), ground_speed * std::sin(heading), 0.0),
      t0);
}

IntruderState ConstantVelocityIntruder::StateAt(double t) const {
  return {p0_ + (t - t0_) * v_, v_};
}

RecordedTrack::RecordedTrack(std::vector<TrackSample> samples, double max_gap)
    : samples_(std::move(samples)), max_gap_(max_gap) {
  if (samples_.size() < 2) {
    throw std::invalid_argument("RecordedTrack: " + std::to_string(samples_.size()) +
                                " samples given, at least 2 are needed");
  }
  if (!(max_gap_ > 0.0)) {
    throw std::invalid_argument("RecordedTrack: max_gap = " + common::FormatNumber(max_gap_) + " s must be > 0");
  }
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const TrackSample& s = samples_[i];
    const std::string where = "RecordedTrack sample " + std::to_string(i);
    if (!std::isfinite(s.t) || !s.position_ned.allFinite()) {
      throw std::invalid_argument(where + ": time or position is not finite");
    }
    if (i > 0 && !(s.t > samples_[i - 1].t)) {
      throw std::invalid_argument(where + ": time " + common::FormatNumber(s.t) +
                                  " s is not after the previous sample's " +
                                  common::FormatNumber(samples_[i - 1].t) + " s");
    }
  }
}

std::vector<TrackSample>::const_iterator RecordedTrack::SegmentEnd(double t) const {
  auto next = std::upper_bound(samples_.begin(), samples_.end(), t,
                               [](double value, const TrackSample& s) { return value < s.t; });
  if (next == samples_.end()) --next;
  return next;
}

bool RecordedTrack::Covers(double t) const {
  if (!(t >= start_time() && t <= end_time())) return false;
  const auto next = SegmentEnd(t);
  const TrackSample& a = *(next - 1);
  return t == a.t || t == next->t || next->t - a.t <= max_gap_;
}

IntruderState RecordedTrack::StateAt(double t) const {
  if (!Covers(t)) {
    throw std::out_of_range("RecordedTrack: t = " + common::FormatNumber(t) +
                            " s is outside the track [" + common::FormatNumber(start_time()) + ", " +
                            common::FormatNumber(end_time()) + "] s or inside a gap longer than " +
                            common::FormatNumber(max_gap_) + " s");
  }
  // The segment that starts at or before t, so that a sample time uses the segment starting
  // there; a segment across a gap has no velocity to give: at a sample bordering one, the
  // other segment's is used, and an isolated sample has none (zero).
  auto next = SegmentEnd(t);
  auto usable = [this](auto end) { return end->t - (end - 1)->t <= max_gap_; };
  if (!usable(next)) {
    if (t == next->t && next + 1 != samples_.end() && usable(next + 1)) {
      ++next;
    } else if (t == (next - 1)->t && next - 1 != samples_.begin() && usable(next - 1)) {
      --next;
    } else {
      return {t == next->t ? next->position_ned : (next - 1)->position_ned, Eigen::Vector3d::Zero()};
    }
  }
  const TrackSample& b = *next;
  const TrackSample& a = *(next - 1);
  const Eigen::Vector3d velocity = (b.position_ned - a.position_ned) / (b.t - a.t);
  return {a.position_ned + (t - a.t) * velocity, velocity};
}

}  // namespace heliguard::dynamics
