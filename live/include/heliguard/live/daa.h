// The detect-and-avoid logic of the live service: the simulation's tracks, guarded sets, decision
// and maneuver law (safety::SafetyController and safety/mode_logic.h), and the mode machine the
// hybrid controller keeps in its discrete variables (position -> safety -> position), driven by
// the service's monotonic clock instead of the simulator's.
#pragma once

#include <heliguard/control/position_controller.h>
#include <heliguard/dynamics/quadrotor_params.h>
#include <heliguard/live/inputs.h>
#include <heliguard/live/outputs.h>
#include <heliguard/live/ownship.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/traffic/geodesy.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace heliguard::live {

struct DaaParams {
  /// The safety logic. Its track.latency_mode must be kAddToReactionTime: the service knows a
  /// report's time of receipt only (InputDispatcher), so max_latency bounds its age.
  safety::SafetyParams safety;
  /// The vehicle: the thrust limit of the maneuver, its drag (ct / m) and the exit check's model.
  dynamics::QuadrotorParams quad;
  /// The waypoint controller as the exit check predicts the return it flies
  /// (control::PredictReturn): the autopilot's, which should be tuned alike.
  control::PositionControllerParams position;
  /// The mission's waypoint the autopilot returns to after a maneuver (geodetic; its height as
  /// the ownship's source gives heights). Required with safety.checked_exit: the exit check
  /// predicts the return to it. Also bounds the heights the ownship flies through (the vertical
  /// screening's OwnVertical), between its own and the waypoint's.
  std::optional<traffic::Geodetic> waypoint;
  /// s between track checks: stale tracks dropped, put-off sets built (SafetyController::Maintain). > 0.
  double track_check_period = 0.5;
  /// m per axis, >= 0: the ownship fix's noise; a fix can jump 6 sqrt(2) times this between two
  /// track checks (safety::PutOff::fix_jump).
  double gps_sigma = 5.0;
  /// s, >= 0: how long the autopilot holds each acceleration command (the setpoint period; the
  /// service sets it). The drag compensation's force is computed for the middle of the hold,
  /// from the velocity the maneuver's net acceleration brings by then, not for its start (a
  /// lag of half the hold otherwise: 0.33 m/s^2 of drag change per 1 m/s, 14 m/s^2 of
  /// acceleration, 25 ms: 0.12 m/s^2 of force off, metres over a maneuver).
  double command_hold = 0.0;
  /// Throws std::invalid_argument naming the field out of range.
  void Validate() const;
};

enum class DaaMode : std::uint8_t { kPosition, kSafety };
const char* ToString(DaaMode mode);

/// What the logic did, for the service's log.
struct DaaEvent {
  enum class Kind : std::uint8_t {
    kConflict,         ///< position -> safety: a guarded set reached
    kRetarget,         ///< safety -> safety: another intruder's set reached
    kClear,            ///< safety -> position: the clear rule (and the exit check) held
    kTrackLost,        ///< the avoided intruder's track was dropped during the maneuver: safety -> position
    kTrackDropped,     ///< no report within its stale_after
    kOutsideEnvelope,  ///< a guarded set built outside the WCERT table's grid
    kOwnshipLost,      ///< no ownship fix within OwnshipParams::stale_after: alert, no commands
    kOwnshipRegained,
  };
  Kind kind = Kind::kConflict;
  double time = 0.0;           ///< the service's monotonic clock, s
  std::uint32_t address = 0;   ///< the intruder concerned (0: none)
  DaaMode mode = DaaMode::kPosition;  ///< the mode after the event
  // For kConflict and kRetarget:
  double heading = 0.0;               ///< flown, rad from north
  double closed_form_heading = 0.0;   ///< eq. 6's, rad
  bool heading_replaced = false;
  double range = 0.0;                 ///< m to the intruder
  double urgency = 0.0;               ///< s (SafetyDecision::urgency)
  Eigen::Vector2d own_fix = Eigen::Vector2d::Zero();       ///< m NE
  Eigen::Vector2d own_velocity = Eigen::Vector2d::Zero();  ///< m/s NE
  // For kClear:
  double exit_margin = 0.0;  ///< m, the checked exit's margin (-1 without the check)
};

/// Where events go (the service's JSON-lines log, a test).
class DaaLog {
 public:
  virtual ~DaaLog() = default;
  virtual void OnEvent(const DaaEvent& event) = 0;
};

/// What the autopilot is to be told at one instant.
struct DaaCommand {
  /// No ownship within its stale_after: the service alerts and commands no maneuver.
  bool alert = false;
  /// While avoiding (and the ownship known): the maneuver's horizontal specific force
  /// (safety::ManeuverForceFor: a* along the heading, plus the drag of the air velocity when
  /// compensating: of the ground velocity, and of the wind the autopilot estimated (WIND_COV)
  /// when the maneuver began, none without an estimate), for the middle of the command's hold
  /// (DaaParams::command_hold), m/s^2 NED, its down component 0 (the autopilot holds the
  /// altitude).
  std::optional<Eigen::Vector3d> acceleration_ned;
  /// Every track with a guarded set that the vertical screening keeps: the avoided one
  /// kHigh / kMoveHorizontally, the others kLow / kReport. Up to AutopilotOutput::kMaxThreats.
  std::span<const Threat> threats;
};

/// The service's logic. Times are the service's monotonic clock, s, non-decreasing. Reports
/// come through OnReport (the InputDispatcher's TrafficSink); Update() then runs the mode
/// machine as the hybrid controller's guards do, sampled at each call:
/// - the track check each track_check_period, on that period's grid of the clock (DropStale,
///   Maintain);
/// - in position, "conflict" once SafetyController::Margin <= 0 (a level, as in the simulation:
///   inside a set at any call starts the maneuver): safety::StartManeuver gives the intruder,
///   eq. 6's heading (or ChooseHeading's in its place) and the range, and the intruder's set is
///   frozen;
/// - in safety, "retarget" when MarginExcept(the avoided) falls to <= 0 from above; "clear" once
///   safety::ClearRule > 0 and, with checked_exit, the exit check run at the last new ownship
///   fix (safety::ExitMargin) > 0; the avoided track dropped lets the clear rule hold (the exit
///   check still applies).
/// The ownship's fix is carried forward from its time to the call's at its velocity (the
/// simulation's fix moves with the vehicle, its error held between fixes) and, while avoiding,
/// with the maneuver's net acceleration (the force commanded less the drag of the ground
/// velocity and the wind drag assumed). The sets built at a report or a track check take the
/// reaction times of the ownship's acceleration then (OwnAcceleration; the out-of-trim tables,
/// SafetyParams::out_of_trim_tables), as the simulation's take the vehicle's.
/// Without a fresh ownship nothing is decided: the mode is
/// kept, the command alerts and holds no acceleration. Nothing allocates per call once the
/// tracks (up to `kMaxTracks` reserved) and their sets are built, except where the safety logic
/// builds a set.
class DetectAndAvoid final : public TrafficSink {
 public:
  static constexpr std::size_t kMaxTracks = 64;  ///< capacity reserved for dropped-track lists

  /// `ownship` and `log` (may be null) must outlive this. Throws std::invalid_argument for
  /// invalid `params`.
  DetectAndAvoid(const DaaParams& params, const OwnshipTracker& ownship, DaaLog* log);

  /// A traffic report, at its time of receipt, with the ownship's velocity then (its last
  /// known one when it is stale: the track is kept going either way).
  void OnReport(const dynamics::AdsbReport& report) override;
  /// Runs the mode machine at `now` and returns what to command (valid until the next call).
  const DaaCommand& Update(double now);

  DaaMode mode() const { return mode_; }
  /// The intruder avoided (empty outside a maneuver).
  std::optional<std::uint32_t> avoided() const { return avoided_; }
  /// The heading flown, rad (meaningful in kSafety).
  double heading() const { return heading_; }
  const safety::SafetyController& safety() const { return safety_; }
  long maneuvers() const { return maneuvers_; }
  long reports() const { return reports_; }

 private:
  void Begin(DaaEvent::Kind kind, double t, const Eigen::Vector2d& fix, const Eigen::Vector2d& vel,
             const OwnshipState& own);
  void End(DaaEvent::Kind kind, double t, std::uint32_t address, double exit_margin);
  // The maneuver's horizontal specific force (ManeuverForceFor) at `ground_velocity`, m/s^2 NE,
  // and the acceleration it gives, less the drag.
  Eigen::Vector2d Force(const Eigen::Vector2d& ground_velocity) const;
  Eigen::Vector2d NetAcceleration(const Eigen::Vector2d& ground_velocity) const;
  DaaEvent Event(DaaEvent::Kind kind, double t, std::uint32_t address = 0) const;
  void Emit(const DaaEvent& e) {
    if (log_) log_->OnEvent(e);
  }
  safety::PutOff PutOffAt(const Eigen::Vector2d& fix) const;
  // The ownship's horizontal acceleration the sets built now take their reaction times for
  // (SafetyController::SetOwnAcceleration), m/s^2: the measured one (OwnshipState::acceleration_ne)
  // and, while maneuvering, the net acceleration commanded at `vel`, whichever is larger; not
  // measured (or no ownship): infinite, beyond every out-of-trim table.
  double OwnAcceleration(const std::optional<OwnshipState>& own, const Eigen::Vector2d& vel) const;
  void TrackCheck(double t, const Eigen::Vector2d& fix, const Eigen::Vector2d& vel, const OwnshipState& own);
  void FillThreats(double t, const OwnshipState& own);

  DaaParams params_;
  const OwnshipTracker& ownship_;
  DaaLog* log_;
  safety::SafetyController safety_;
  double max_force_;
  // The mode machine: the hybrid controller's discrete variables.
  DaaMode mode_ = DaaMode::kPosition;
  std::optional<std::uint32_t> avoided_;
  double heading_ = 0.0;
  double start_range_ = 0.0;
  double maneuver_start_ = 0.0;
  double exit_margin_ = -1.0;  // the exit check's last margin (-1: not checked)
  double retarget_margin_ = 0.0;
  Eigen::Vector2d wind_drag_ = Eigen::Vector2d::Zero();
  // The clock and the ownship.
  std::optional<Eigen::Vector3d> waypoint_ned_;
  std::optional<double> next_track_check_;
  std::optional<double> last_fix_time_;
  std::optional<OwnshipState> last_own_;
  bool ownship_lost_ = false;
  control::PredictedReturn prediction_;
  std::vector<std::uint32_t> dropped_, outside_;
  std::array<Threat, AutopilotOutput::kMaxThreats> threats_{};
  DaaCommand command_;
  long maneuvers_ = 0;
  long reports_ = 0;
};

}  // namespace heliguard::live
