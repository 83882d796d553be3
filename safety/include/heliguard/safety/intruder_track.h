// An intruder track: ADS-B reports into a constant-velocity Kalman filter, with latency handling.
#pragma once

#include <heliguard/dynamics/adsb_link.h>

#include <Eigen/Core>

#include <cstdint>

namespace heliguard::safety {

/// How the age of a report (its latency) is handled.
enum class LatencyMode {
  /// The paper's way: a report is used as if it were current at its receipt, and the safety
  /// controller reacts earlier by the worst-case latency (added to the reaction time).
  kAddToReactionTime,
  /// Each report is filtered at its time of applicability and the track is extrapolated to the
  /// present; the reaction time is the WCERT alone.
  kPropagateByAge,
};

/// Kalman filter parameters. Defaults: the paper's 5 m GPS error; 1 m/s on the broadcast
/// velocity; white-acceleration process noise of 1 m^2/s^3 (a helicopter holding heading and
/// speed, the paper's assumption, with room for small changes).
struct TrackParams {
  double position_sigma = 5.0;    ///< m, > 0
  double velocity_sigma = 1.0;    ///< m/s, > 0
  double acceleration_psd = 1.0;  ///< m^2/s^3, >= 0
  double stale_after = 5.0;       ///< s without a report before the track is dropped, > 0
  LatencyMode latency_mode = LatencyMode::kPropagateByAge;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// Horizontal track of one aircraft (north, east). State [p, v] with its covariance at the time
/// of the last processed report. Out-of-order and duplicate reports (not newer than the last
/// processed one) are skipped and counted; so are reports from another address.
class IntruderTrack {
 public:
  IntruderTrack(const TrackParams& params, std::uint32_t address);

  /// Processes a report (see LatencyMode for which time it is filtered at). Returns whether it
  /// was used. Allocation-free.
  bool Update(const dynamics::AdsbReport& report);

  bool initialized() const { return initialized_; }
  std::uint32_t address() const { return address_; }
  /// Time of receipt of the last used report, s.
  double last_receipt() const { return last_receipt_; }
  /// Whether no report arrived for longer than stale_after at time t.
  bool Stale(double t) const { return !initialized_ || t - last_receipt_ > params_.stale_after; }

  /// Constant-velocity extrapolation to time t (s): position (m), velocity (m/s) and the 1-sigma
  /// radius of the position uncertainty (m), which grows while the track coasts.
  Eigen::Vector2d PositionAt(double t) const { return x_.head<2>() + (t - t_) * x_.tail<2>(); }
  Eigen::Vector2d velocity() const { return x_.tail<2>(); }
  double PositionSigmaAt(double t) const;

  long used() const { return used_; }
  long skipped() const { return skipped_; }
  const TrackParams& params() const { return params_; }

 private:
  void Predict(double dt);

  TrackParams params_;
  std::uint32_t address_;
  bool initialized_ = false;
  double t_ = 0.0;             // time of the estimate
  double last_receipt_ = 0.0;  // receipt time of the last used report
  double last_measured_ = -1e300;  // time the last used report was filtered at
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d p_ = Eigen::Matrix4d::Zero();
  long used_ = 0, skipped_ = 0;
};

}  // namespace heliguard::safety
