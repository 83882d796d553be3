// The ownship as a detect-and-avoid service beside an autopilot knows it: the autopilot's
// GLOBAL_POSITION_INT, LOCAL_POSITION_NED and ATTITUDE (or a GDL90 receiver's Ownship Report when
// there is no autopilot link), in one local NED frame with the traffic, and how old it is.
#pragma once

#include <heliguard/traffic/geodesy.h>
#include <heliguard/traffic/mavlink_autopilot.h>
#include <heliguard/traffic/record.h>

#include <Eigen/Core>

#include <optional>

namespace heliguard::live {

struct OwnshipParams {
  /// s without a position fix after which the ownship is unknown (At() is empty: the service
  /// alerts and commands no maneuver). > 0, finite.
  double stale_after = 1.0;
  /// s a LOCAL_POSITION_NED velocity (float m/s) is preferred for, over GLOBAL_POSITION_INT's
  /// (cm/s) and the Ownship Report's (1 knot). > 0, finite.
  double velocity_fresh_for = 0.5;
  /// Origin of the local NED frame in which the ownship and the traffic meet; empty: the first
  /// position fix. Heights are the sources' own (GLOBAL_POSITION_INT's above mean sea level,
  /// GDL90's pressure altitude): as for recorded traffic, no geoid or QNH correction is applied.
  std::optional<traffic::Geodetic> reference;
  /// s a WIND_COV estimate counts for (the autopilot streams it at about 1 Hz). > 0, finite.
  double wind_fresh_for = 5.0;
  /// s, > 0, finite: the horizontal acceleration (OwnshipState::acceleration_ne) is the change of
  /// the velocity between two samples at least this far apart, over their time apart. Shorter
  /// differences amplify the velocity's noise: 0.05 m/s over 0.2 s is 0.25 m/s^2.
  double acceleration_window = 0.2;
  /// Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

struct OwnshipState {
  double fix_time = 0.0;  ///< monotonic time of the position fix, s
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< m, in frame()
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  ///< m/s over ground
  /// Monotonic time of the velocity, s: a LOCAL_POSITION_NED's may be newer than the fix (an
  /// autopilot streams it faster than its GNSS fixes).
  double velocity_time = 0.0;
  /// Roll, pitch, yaw (rad, ZYX) from ATTITUDE, when one came within stale_after.
  std::optional<Eigen::Vector3d> attitude;
  /// The autopilot's horizontal wind estimate (WIND_COV), m/s NE, the air's motion, when one
  /// came within wind_fresh_for.
  std::optional<Eigen::Vector2d> wind_ne;
  /// The horizontal acceleration over ground, m/s^2 NE: the velocity's change over the last
  /// acceleration_window or more, taken when the later sample came. Empty until two samples that
  /// far apart, and again after a gap of more than stale_after between samples (or the clock
  /// going back).
  std::optional<Eigen::Vector2d> acceleration_ne;
};

/// Times are the service's monotonic clock at receipt, s (the autopilot's time_boot_ms is its own
/// clock and is used only to drop repeats). Nothing allocates after the first fix.
class OwnshipTracker {
 public:
  /// Throws std::invalid_argument for invalid `params`.
  explicit OwnshipTracker(const OwnshipParams& params);

  /// A position fix (and a velocity, unless a fresh LOCAL_POSITION_NED has one); whether it was
  /// taken. A repeat of the last fix's time_boot_ms is not; an earlier one (the autopilot
  /// restarted) is. Neither is a position out of traffic::GeodeticInRange (nothing throws).
  bool OnGlobalPosition(const traffic::mavlink::GlobalPositionInt& m, double now);
  /// Its velocity only: its position is relative to the autopilot's own origin, not the frame's.
  void OnLocalPosition(const traffic::mavlink::LocalPositionNed& m, double now);
  void OnAttitude(const traffic::mavlink::Attitude& m, double now);
  /// The autopilot's wind estimate.
  void OnWind(const traffic::mavlink::WindCov& m, double now);
  /// A GDL90 Ownship Report (TrafficRecord::ownship): position, and velocity from its ground
  /// speed, track and vertical rate where it has them; whether it was taken (not without an
  /// altitude, nor out of range).
  bool OnOwnshipReport(const traffic::TrafficRecord& r, double now);

  /// The ownship at monotonic time `now`: its last fix, or empty when there is none within
  /// stale_after (or the clock went back past it).
  std::optional<OwnshipState> At(double now) const;
  /// The local frame (empty until the first fix when no reference was configured).
  const std::optional<traffic::LocalNed>& frame() const { return frame_; }
  long fixes() const { return fixes_; }

 private:
  bool Fix(const traffic::Geodetic& p, double now);
  // Takes velocity `v` (m/s NED) of time t (s) into the last fix, and the acceleration from it.
  void TakeVelocity(const Eigen::Vector3d& v, double t);
  OwnshipParams params_;
  std::optional<traffic::LocalNed> frame_;
  std::optional<OwnshipState> last_;
  std::optional<std::uint32_t> last_boot_ms_;
  double local_velocity_time_ = -1e300;
  Eigen::Vector3d local_velocity_ = Eigen::Vector3d::Zero();
  double attitude_time_ = -1e300;
  Eigen::Vector3d attitude_ = Eigen::Vector3d::Zero();
  double wind_time_ = -1e300;
  Eigen::Vector2d wind_ = Eigen::Vector2d::Zero();
  // The velocity sample the next acceleration is differenced from (time < -1e299: none).
  double anchor_time_ = -1e300;
  Eigen::Vector3d anchor_velocity_ = Eigen::Vector3d::Zero();
  long fixes_ = 0;
};

}  // namespace heliguard::live
