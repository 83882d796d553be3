// Intruder aircraft (the helicopter): constant velocity, or a recorded track.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace heliguard::dynamics {

/// Kinematic state of an intruder at one time, NED.
struct IntruderState {
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  ///< m/s
};

/// An aircraft whose motion is given, not simulated (the paper's helicopter ignores the drone).
class Intruder {
 public:
  virtual ~Intruder() = default;
  /// State at time `t` (s). Throws std::out_of_range where !Covers(t).
  virtual IntruderState StateAt(double t) const = 0;
  /// Whether the motion is known at time `t` (s).
  virtual bool Covers(double t) const = 0;
};

/// Constant heading and speed, the paper's assumption: p(t) = p0 + v (t - t0), for all t.
class ConstantVelocityIntruder final : public Intruder {
 public:
  /// Throws std::invalid_argument if a value is not finite.
  ConstantVelocityIntruder(const Eigen::Vector3d& position_ned_at_t0,
                           const Eigen::Vector3d& velocity_ned, double t0 = 0.0);
  /// Level flight at `ground_speed` (m/s, >= 0) on `heading` (rad, clockwise from north).
  static ConstantVelocityIntruder FromHeading(const Eigen::Vector3d& position_ned_at_t0,
                                              double heading, double ground_speed,
                                              double t0 = 0.0);

  IntruderState StateAt(double t) const override;
  bool Covers(double) const override { return true; }

 private:
  Eigen::Vector3d p0_;
  Eigen::Vector3d v_;
  double t0_;
};

/// One time-stamped position of a recorded track.
struct TrackSample {
  double t = 0.0;                                    ///< s
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< m
};

/// A recorded track: positions linearly interpolated between samples; the velocity is the
/// slope of the segment that contains t (the later segment at a sample time, the last segment
/// at the final sample). Outside [start_time(), end_time()] the aircraft is not known, nor
/// strictly inside a gap between samples longer than max_gap (a receiver that lost the
/// aircraft for a while: straight-line interpolation across it would invent a path). At a
/// sample that borders a gap the velocity is the other segment's, and zero at a sample with
/// gaps on both sides.
class RecordedTrack final : public Intruder {
 public:
  /// Throws std::invalid_argument with the offending index when there are fewer than two
  /// samples, a time is not strictly increasing, or a value is not finite, and for a max_gap
  /// (s) that is not > 0.
  explicit RecordedTrack(std::vector<TrackSample> samples,
                         double max_gap = std::numeric_limits<double>::infinity());

  IntruderState StateAt(double t) const override;
  bool Covers(double t) const override;
  double start_time() const { return samples_.front().t; }
  double end_time() const { return samples_.back().t; }
  double max_gap() const { return max_gap_; }
  const std::vector<TrackSample>& samples() const { return samples_; }

 private:
  // The first sample strictly after t (the last sample at or after end_time()).
  std::vector<TrackSample>::const_iterator SegmentEnd(double t) const;

  std::vector<TrackSample> samples_;
  double max_gap_;
};

}  // namespace heliguard::dynamics
