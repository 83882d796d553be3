// An intruder track: ADS-B reports into a constant-velocity Kalman filter, with latency handling.
#pragma once

#include <heliguard/dynamics/adsb_link.h>

#include <Eigen/Core>

#include <array>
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
  /// The innovation gate: a report whose normalized innovation squared y' S^-1 y (position and
  /// velocity, 4 degrees of freedom) exceeds it is inconsistent with the track and not used. A
  /// report that fits the filter's model exceeds 33.4 with probability 1e-6
  /// (P(chi2_4 > x) = exp(-x/2) (1 + x/2)); a 1 km position glitch exceeds it by orders of
  /// magnitude. > 0; infinity: no gate.
  double innovation_gate = 33.4;
  /// A report's velocity must agree with where its positions went: over the used reports of the
  /// last velocity_window s (at least 3, spanning at least half the window), the mean reported
  /// velocity and the displacement per second may differ by this much (m/s, > 0) beyond six
  /// sigma of their noise (6 sqrt(2) position_sigma / span and 6 velocity_sigma / sqrt(n)),
  /// else the track is flagged (IntruderTrack::velocity_inconsistent()).
  double velocity_tolerance = 5.0;
  double velocity_window = 5.0;  ///< s, > 0

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// What became of a report given to a track.
enum class ReportOutcome {
  kUsed,       ///< filtered into the track
  kRestarted,  ///< the track was inconsistent with this report and the one before it, which agree: restarted from them
  kRejected,   ///< inconsistent with the track (the innovation gate): not used
  kSkipped,    ///< not newer than the last one, another address's, or not finite
};

/// Horizontal track of one aircraft (north, east). State [p, v] with its covariance at the time
/// of the last processed report; beside it, the last used report's altitude and vertical rate
/// (for the vertical screening, SafetyParams::vertical). Out-of-order and duplicate reports (not newer than the last
/// processed one) are skipped and counted; so are reports from another address.
///
/// Real reports glitch (a position off by a kilometre in one report): a report outside the
/// innovation gate is rejected and counted, and the track coasts. A track that has become
/// wrong (the aircraft turned harder than the filter's process noise allows) would reject
/// every report from then on: so a rejected report also starts a candidate track, and when the
/// next report is rejected by the track but fits the candidate, the candidate replaces the
/// track (a restart, counted). Isolated glitches do not agree with each other and never
/// restart it; the track's speed is the filter's, never a difference of raw positions.
class IntruderTrack {
 public:
  IntruderTrack(const TrackParams& params, std::uint32_t address);

  /// Processes a report (see LatencyMode for which time it is filtered at). Allocation-free.
  ReportOutcome Update(const dynamics::AdsbReport& report);

  bool initialized() const { return initialized_; }
  std::uint32_t address() const { return address_; }
  /// Time of receipt of the last used report, s.
  double last_receipt() const { return last_receipt_; }
  /// Whether no report arrived for longer than stale_after at time t.
  bool Stale(double t) const { return !initialized_ || t - last_receipt_ > params_.stale_after; }

  /// Constant-velocity extrapolation to time t (s): position (m), velocity (m/s) and the 1-sigma
  /// radius of the position uncertainty (m), which grows while the track coasts.
  Eigen::Vector2d PositionAt(double t) const { return track_.x.head<2>() + (t - track_.t) * track_.x.tail<2>(); }
  Eigen::Vector2d velocity() const { return track_.x.tail<2>(); }
  double PositionSigmaAt(double t) const;
  /// The last used report's altitude (NED z, m) carried to time t at its vertical rate.
  double AltitudeAt(double t) const { return vertical_z_ + (t - vertical_t_) * vertical_rate_; }
  /// The last used report's vertical velocity (NED, m/s: positive down).
  double vertical_rate() const { return vertical_rate_; }
  /// Whether the last used report's altitude was barometric (AdsbReport::pressure_altitude).
  bool pressure_altitude() const { return pressure_altitude_; }
  /// The emitter category of the last used report that gave one (dynamics::kEmitter...; 0
  /// while none has).
  std::uint8_t emitter_category() const { return emitter_category_; }
  /// The time the estimate (PositionAt, velocity) was true at, s: the last used report's time of
  /// applicability (kPropagateByAge) or receipt (kAddToReactionTime). PositionAt(t) is dead
  /// reckoned from it at constant velocity.
  double estimate_time() const { return track_.t; }

  long used() const { return used_; }
  long skipped() const { return skipped_; }
  long rejected() const { return rejected_; }
  long restarts() const { return restarts_; }
  /// Whether the last check found the reported velocity at odds with the positions (see
  /// TrackParams::velocity_tolerance), and by how much beyond the tolerance's noise bound, m/s.
  bool velocity_inconsistent() const { return velocity_inconsistent_; }
  double velocity_mismatch() const { return velocity_mismatch_; }
  /// How many times the track has been flagged (each time the flag went up).
  long velocity_flags() const { return velocity_flags_; }
  /// Whether the last Update() raised the flag.
  bool velocity_flag_raised() const { return velocity_flag_raised_; }
  const TrackParams& params() const { return params_; }

 private:
  // A constant-velocity estimate [p, v] with its covariance, at time t.
  struct Estimate {
    double t = 0.0;
    Eigen::Vector4d x = Eigen::Vector4d::Zero();
    Eigen::Matrix4d p = Eigen::Matrix4d::Zero();
  };
  void Predict(Estimate& e, double dt) const;
  // The estimate a report alone gives.
  Estimate Start(const Eigen::Vector4d& z, double t) const;
  // Filters z into `e` (already at z's time) if its normalized innovation squared is within
  // the gate; returns whether it was.
  bool Correct(Estimate& e, const Eigen::Vector4d& z) const;
  // Keeps a used report's altitude, vertical rate and altitude reference, and its emitter
  // category when it gives one.
  void KeepVertical(const dynamics::AdsbReport& r, double t);
  // Records a used report's position and velocity and checks them against each other.
  void CheckVelocity(double t, const Eigen::Vector4d& z);

  // The last used reports (a ring), for the velocity check.
  static constexpr int kHistory = 32;
  struct Used {
    double t = 0.0;
    Eigen::Vector4d z = Eigen::Vector4d::Zero();
  };
  std::array<Used, kHistory> history_{};
  int history_size_ = 0, history_next_ = 0;
  bool velocity_inconsistent_ = false;
  bool velocity_flag_raised_ = false;
  double velocity_mismatch_ = 0.0;
  long velocity_flags_ = 0;

  TrackParams params_;
  std::uint32_t address_;
  bool initialized_ = false;
  Estimate track_;
  Estimate candidate_;            // from the last rejected report, while has_candidate_
  bool has_candidate_ = false;
  double last_receipt_ = 0.0;     // receipt time of the last used report
  // The vertical channel: the last used report's altitude, at its time, and vertical rate.
  double vertical_t_ = 0.0, vertical_z_ = 0.0, vertical_rate_ = 0.0;
  bool pressure_altitude_ = false;
  std::uint8_t emitter_category_ = 0;
  double last_measured_ = -1e300;  // time the last report not skipped was filtered at
  long used_ = 0, skipped_ = 0, rejected_ = 0, restarts_ = 0;
};

}  // namespace heliguard::safety
