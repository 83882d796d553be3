// The horizontal safety controller (paper section IV): guarded sets per intruder, the decision
// (inside or not, the optimal heading and acceleration), and the control conversion of eq. 9.
#pragma once

#include <heliguard/control/position_controller.h>
#include <heliguard/control/sliding_mode.h>
#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/guarded_set.h>
#include <heliguard/reach/maneuvering_set.h>
#include <heliguard/safety/intruder_track.h>
#include <heliguard/safety/wcert_table.h>

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace heliguard::safety {

/// When an intruder is a threat in the vertical (SafetyParams::vertical): when it is, or can
/// become within the horizon, closer vertically than the threshold. Off: every intruder is a
/// threat whatever its altitude (the paper's horizontal logic).
struct VerticalParams {
  bool enabled = false;
  /// m, > 0: 76.2 m (250 ft), the vertical extent of loss of well clear in ASTM
  /// F3442/F3442M-23 for small drones meeting traffic that includes rotorcraft (its near
  /// mid-air collision is 100 ft, 30.5 m). It must also hold the ownship's height error and the
  /// report's altitude resolution (GDL90: 25 ft).
  double threshold = 76.2;
  /// m/s, >= 0: how far the intruder's vertical rate may depart from its reported one within
  /// the horizon (2.54 m/s, 500 ft/min: a pilot starting a climb or descent); the ownship's
  /// heights are its own to bound (OwnVertical).
  double rate_margin = 2.54;
  /// s, >= 0: the horizon is the time the intruder needs to close the horizontal range at the
  /// relative speed (beyond it the encounter is past its closest approach) plus this margin.
  double horizon_margin = 10.0;
  /// m, >= 0, added to the threshold when the intruder's altitude is barometric and the
  /// ownship's pressure altitude is not known (OwnVertical::pressure_offset): pressure altitude on
  /// the standard setting departs from the geometric height by about 8.3 m per hPa of QNH off
  /// 1013.25 hPa, plus a few per cent of the height for a non-standard temperature. 300 m
  /// covers QNH within 36 hPa of standard (977 to 1049 hPa).
  double pressure_uncertainty = 300.0;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// The heights the ownship can be at within the horizon, for the vertical screening
/// (SafetyController::SetOwnVertical), as geometric NED z (GNSS): within [z_min, z_max], widened
/// by rate_bound per second of the horizon. A mission flown to a waypoint: its height now and
/// the waypoint's, no rate; a mode that climbs as it likes: its height, its climb limit.
struct OwnVertical {
  double z_min = 0.0, z_max = 0.0;  ///< m, NED z
  double rate_bound = 0.0;          ///< m/s, >= 0
  /// Its pressure altitude (standard setting) less its geometric height, as NED z, m, when it
  /// has a barometer: barometric intruder altitudes are then brought to geometric by it, and
  /// the threshold needs no widening.
  std::optional<double> pressure_offset;
};

/// Why `table` cannot serve as a widened table (SafetyParams::widened_wcert_tables) for r_min
/// `r_min` (m), the maneuver `compensate_drag` and a_max over [a_lo, a_hi] (m/s^2): " is empty",
/// " is for r_min ...", " was computed for ...", " covers a_max ..."; empty when it can.
std::string WidenedTableMismatch(const WcertTable* table, double r_min, bool compensate_drag, double a_lo,
                                 double a_hi);

/// Why `table` cannot serve as an out-of-trim table (SafetyParams::out_of_trim_tables) for r_min
/// `r_min` (m), the maneuver `compensate_drag` and a_max over [a_lo, a_hi] (m/s^2): " is empty",
/// " starts in trim ...", " is for r_min ...", " was computed for ...", " covers a_max ...";
/// empty when it can.
std::string OutOfTrimTableMismatch(const WcertTable* table, double r_min, bool compensate_drag, double a_lo,
                                   double a_hi);

/// Safety-controller parameters (SI units). Defaults: the paper's Fig. 6 (a_max 14 m/s^2,
/// r_min 20 m, WCERT 0.1 s) with the 5 m GPS error as the inflation radius.
struct SafetyParams {
  double max_acceleration = 14.0;  ///< a_max, m/s^2, > 0
  double min_separation = 20.0;    ///< r_min, m, > 0
  double reaction_time = 0.1;      ///< WCERT, s, >= 0 (without wcert_table)
  /// Optional: each guarded set then takes its WCERT from this table when it is built, at
  /// a_max, the set's rounded relative speed and the ownship's air-speed bound (its ground
  /// speed plus wind_bound), by WcertTable::Bound (which never refuses: a point outside the
  /// grid is counted, SafetyController::outside_envelope_builds). The table must be for this
  /// maneuver (compensate_drag), r_min, and cover a_max.
  std::shared_ptr<const WcertTable> wcert_table;
  /// Tables for separations above r_min, for the sets widen_separation widens: a set widened to
  /// r + rho takes its reaction time from the table of the smallest r_min at or above r + rho,
  /// or, where more, from wcert_table or a widened table of a smaller r_min (the searched
  /// reaction times rise with r_min, the maneuver being longer, but not at every node: taking
  /// the largest is the lookup's "largest surrounding value" along r_min). A set no table
  /// covers is the disk offset, with wcert_table's reaction time. Used only with wcert_table;
  /// each must be for this maneuver and cover a_max, like it.
  std::vector<std::shared_ptr<const WcertTable>> widened_wcert_tables;
  /// Tables for maneuvers that start out of trim (WcertTable::start_acceleration above 0), as a
  /// second maneuver's while the waypoint controller brakes back to cruise. A set built while the
  /// ownship accelerates (SafetyController::SetOwnAcceleration) at a above 0 takes the largest
  /// reaction time of wcert_table and every table here whose start acceleration is at or below
  /// the smallest one at or above a (the largest along the start acceleration, as along r_min:
  /// the searched WCERT rises with it, but not at every node). Above the largest start
  /// acceleration, the largest table's, and the set counts as built outside the envelope. A
  /// widened set adds what that takes beyond wcert_table to its own (the excess is searched at
  /// r_min, not at r + rho: a policy, docs/wcert.md). Used only with wcert_table; each must be
  /// for this maneuver, r_min and cover a_max, like it. Empty: every start is taken as in trim.
  std::vector<std::shared_ptr<const WcertTable>> out_of_trim_tables;
  /// What the wind can add to the ownship's ground speed to give its air speed, m/s, >= 0: the
  /// wind the mission is flown in (forecast or measured), as a bound on its speed.
  double wind_bound = 0.0;
  /// Envelope protection: the mission's cruise is capped at CruiseCap(), so that cruise plus
  /// the wind bound stays within the table's air speeds, where the WCERT is bounded (it grows
  /// fast beyond: the shipped table's 2.3 s at its top 38.5 m/s, for a_max 14 m/s^2).
  bool envelope_protection = false;
  double envelope_margin = 1.0;  ///< m/s the cap keeps below the table's top air speed, >= 0
  double max_latency = 2.0;        ///< worst ADS-B latency, s, >= 0 (added under kAddToReactionTime)
  double inflation = 5.0;          ///< position-uncertainty radius, m, >= 0 (with risk_budget: the least)
  /// The inflation from the position uncertainty itself, for a stated risk: in (0, 1), each
  /// guarded set is inflated by the radius the error of the estimated relative position exceeds
  /// with this probability when the set is built. That error is the ownship's fix error
  /// (own_position_sigma per axis) less the track's (IntruderTrack::PositionSigmaAt, the
  /// filter's own covariance, whose measurement sigma TrackParams::position_sigma is only the
  /// prior), independent and Gaussian: |e| exceeds k sqrt(own^2 + track^2) with probability
  /// exp(-k^2 / 2), so k = sqrt(2 ln(1 / risk_budget)) (3.72 for 1e-3). The radius is rounded up
  /// to kInflationStep and is at least `inflation`; a set inflated by up to one step more than
  /// needed is kept (each distinct inflation is a new set, and the track's sigma swings
  /// between reports). 0: `inflation` alone, whatever the noise.
  double risk_budget = 0.0;
  double own_position_sigma = 0.0;  ///< m per axis, >= 0: the ownship's fix error (with risk_budget)
  static constexpr double kInflationStep = 2.0;  ///< m
  /// Guarded sets are built for the relative speed rounded up to this step (m/s, > 0) and kept
  /// while the rounded speed does not change: K_h and the early-reaction lift grow with the
  /// speed, so the rounding is conservative, and a steady encounter rebuilds only when the
  /// speed really changes.
  double speed_quantum = 0.5;
  /// Off: the paper's maneuver (a_max along theta*, nothing else). On: the maneuver also cancels
  /// the translational drag of the air velocity, (ct/m) v of the ground velocity plus the wind's
  /// share the waypoint controller had learned before it (ManeuverForce), so that the closed
  /// form's "cruise velocity plus a_max" holds in cruise and in wind. A WCERT table says which
  /// maneuver it was computed for (WcertTable::compensate_drag).
  bool compensate_drag = false;
  TrackParams track;
  VerticalParams vertical;
  /// The avoid set's shape; empty: the closed form (reach::AvoidSet) for max_acceleration and
  /// min_separation. A model given here must be for those two values.
  std::shared_ptr<const reach::AvoidSetModel> avoid_set;
  /// The avoid set of a helicopter that turns and changes speed; empty: none. An intruder it
  /// guards (UsesManeuveringSet) is inside when either set says so, the closed-form guarded set
  /// or this one, evaluated with the track's age, the guarded set's reaction time and inflation
  /// (reach::ManeuveringAvoidSet::Evaluate); where its tables do not hold the state (a faster
  /// intruder or ownship) the closed form alone decides. It must be for max_acceleration and
  /// min_separation, and the tracks must propagate by age (track.latency_mode): its margin
  /// covers the age itself.
  std::shared_ptr<const reach::ManeuveringAvoidSet> maneuvering;
  /// The maneuvering set guards rotorcraft (emitter category 7) and, with this, intruders whose
  /// reports carry no category (0): what they are is not known. Other categories fly straight
  /// enough for the closed form (fixed-wing traffic's turn radius at its speed).
  bool maneuvering_for_unknown = true;
  /// m, > 0: a maneuver against an intruder the maneuvering set guards may also end once that
  /// set, as it would be rebuilt at the ownship's speed then (ManeuveringMarginNow), is this far
  /// clear and every other intruder's set is clear: its guard holds from there on, so the route
  /// resumes without waiting for the closest approach, which a turning helicopter makes hard to
  /// tell. The margin is the hysteresis against switching straight back.
  double maneuvering_clear = 30.0;
  /// On: a maneuver ends only once the return the waypoint controller would fly from the
  /// ownship's state then (control::PredictReturn) keeps clear of every guarded set
  /// (SafetyController::ReturnMargin) by return_margin: so that the next activation, if any,
  /// starts from its cruise, the state the WCERT table's nodes are computed for, or, with
  /// out_of_trim_tables, is covered by the reaction time of the return's acceleration. Off: the
  /// paper's exit rule alone (past the closest approach, range above its value at activation),
  /// the default. On in heliguard's configuration (sim::HeliguardScenario) and the campaigns.
  bool checked_exit = false;
  /// m, >= 0: how far clear of the guarded sets the predicted return must stay: the
  /// prediction's error against the 6-DOF closed loop (under 3.5 m after the maneuvers of
  /// ClosedLoopTest.TheReturnIsWhatPredictReturnSays) with room to spare.
  double return_margin = 5.0;
  /// On: each guarded set is inflated by widening the separation, K_h for r + inflation raised
  /// by the early reaction (reach::GuardedSetOptions::widen_separation), and the maneuver flies
  /// eq. 6's heading for r + inflation. That set contains the disk offset, and the heading it
  /// gives at an estimate within the inflation of the truth keeps the truth r clear (the
  /// relative motion under one heading is the same from every start, shifted), where the disk
  /// offset only promises that some heading would: near head-on, the estimate's error can make
  /// eq. 6 dodge to the wrong side of the intruder's path. Off: the disk offset (the paper's
  /// inflation), the default. On in heliguard's configuration (sim::HeliguardScenario) and the
  /// campaigns. Needs an avoid-set model that can widen (reach::AvoidSetModel::Widened).
  /// Only a set whose relative speed v is above the braking speed of the widened set,
  /// v^2 > 2 a_max (r_min + rho), is widened; slower ones are the disk offset. Below it eq. 6
  /// brakes the relative velocity, its heading continuous across the intruder's path (no side
  /// to flip), and the widened set would ask that braking of more encounters and for longer:
  /// in a slow overtake, matching a helicopter's speed the drag does not let the quadrotor reach
  /// (AvoidSet's vehicle has no top speed; see docs/safety-claims.md).
  bool widen_separation = false;
  /// On: a maneuver flies eq. 6's heading only if the drag-limited point mass (ChooseHeading,
  /// maneuver_prediction.h) predicts it keeps r_min, plus the set's inflation when the set is
  /// widened, from the estimated state at activation; otherwise the heading that model predicts
  /// the widest pass for, if it is heading_margin wider. Eq. 6's vehicle has no top speed: against a helicopter overtaking
  /// faster than the quadrotor can fly, its heading can run the quadrotor ahead of it into a
  /// chase the drag loses, long after the WCERT search's horizon (WcertSearch::Duration).
  /// A replaced heading has no WCERT of its own: the reaction time is the set's, computed for
  /// eq. 6's. Off: eq. 6 always, the default. On in heliguard's configuration
  /// (sim::HeliguardScenario) and the campaigns.
  bool drag_limited_heading = false;
  /// m, >= 0: how much wider the replacing heading's predicted pass must be than eq. 6's
  /// (ChooseHeading): more than the prediction's error against the 6-DOF flight where eq. 6's
  /// heading is near the model's best as well (0.7 m on encounter 373555's 10 m pass).
  double heading_margin = 5.0;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
  /// Whether the maneuvering set guards an intruder of emitter category `category`.
  bool UsesManeuveringSet(std::uint8_t category) const {
    return maneuvering && (category == dynamics::kEmitterRotorcraft ||
                           (maneuvering_for_unknown && category == dynamics::kEmitterNoInformation));
  }
  /// The latency the guarded sets add to the WCERT, s (max_latency under kAddToReactionTime).
  double AddedLatency() const { return track.latency_mode == LatencyMode::kAddToReactionTime ? max_latency : 0.0; }
  /// The inflation (m) a set built with the ownship at ground speed `own_speed` (m/s) gets. Under
  /// kAddToReactionTime a report is used as if current at its receipt, so the intruder is up to
  /// its velocity times max_latency ahead of its track: relative to the ownship, that is the
  /// relative velocity times the latency, which the latency added to the reaction time lifts
  /// the set by, less the ownship's own velocity times the latency, which only a disk of
  /// max_latency times the ownship's speed covers (nothing at rest, the paper's analysis). The
  /// speed is rounded up to kOwnSpeedStep, so that a set is rebuilt only when that changes.
  /// With risk_budget, the set's base inflation follows the track's 1-sigma radius `track_sigma`
  /// (m) as risk_budget says; without it, `track_sigma` is not used.
  double InflationFor(double own_speed, double track_sigma = 0.0) const;
  /// The radius (m) the relative-position error exceeds with probability risk_budget, for the
  /// track's 1-sigma radius `track_sigma` (m): see risk_budget. 0 without a risk budget.
  double RiskRadius(double track_sigma) const;
  static constexpr double kOwnSpeedStep = 5.0;  ///< m/s
  /// The early-reaction time the guarded sets use without a table, s.
  double EffectiveReactionTime() const { return reaction_time + AddedLatency(); }
  /// The early-reaction time a set for relative speed v (m/s) gets at air-speed bound
  /// `airspeed` (m/s): the table's (WcertTable::Bound) plus the latency added, or
  /// EffectiveReactionTime() without a table. `outside`: the table's grid did not hold the point.
  /// With the ownship accelerating at `acceleration` (m/s^2, horizontal), also what the start
  /// out of trim adds (OutOfTrimExcess).
  WcertBound ReactionTimeFor(double v, double airspeed, double acceleration = 0.0) const;
  /// The same for a set widened by `inflation` (m), when widen_separation can widen it: from the
  /// widened table that covers r + inflation (widened_wcert_tables), or EffectiveReactionTime()
  /// without a table. Empty when the set is to be the disk offset instead (widen_separation off,
  /// v at or below the widened set's braking speed, or no widened table covers it).
  std::optional<WcertBound> WidenedReactionTimeFor(double v, double airspeed, double inflation,
                                                   double acceleration = 0.0) const;
  /// What a start out of trim at horizontal acceleration `acceleration` (m/s^2) adds to
  /// wcert_table's reaction time for relative speed v (m/s) at air-speed bound `airspeed` (m/s),
  /// s (see out_of_trim_tables): 0 at 0, without out_of_trim_tables or without wcert_table.
  /// `outside`: above the largest start acceleration (or not finite), or off a table's grid.
  WcertBound OutOfTrimExcess(double v, double airspeed, double acceleration) const;
  /// The cruise speed the envelope allows, m/s: the table's top air speed less wind_bound and
  /// envelope_margin, but at least kSlowestCruise (a wind that alone leaves the envelope is not
  /// cured by hovering: those sets are built outside the grid and counted). Infinite without
  /// envelope_protection, a table, or a table with air speeds.
  double CruiseCap() const;
  static constexpr double kSlowestCruise = 1.0;  ///< m/s
};

/// The avoid set `params` fly: params.avoid_set, or the closed form for their a_max and r_min.
std::shared_ptr<const reach::AvoidSetModel> AvoidSetOf(const SafetyParams& params);

/// What became of a report (SafetyController::OnReport): its track's outcome, and which track.
struct ReportResult {
  ReportOutcome outcome = ReportOutcome::kSkipped;
  std::size_t track = 0;  ///< index of the report's address's track (track())
  /// A guarded set was built for this report outside the WCERT table's grid (its reaction
  /// time is the out-of-grid policy's, WcertTable::Bound).
  bool outside_envelope = false;
};

/// What the safety controller decides for the ownship at one instant.
struct SafetyDecision {
  bool inside = false;  ///< the ownship is in (or on) the most urgent intruder's guarded set
  std::optional<std::size_t> intruder{};  ///< index of the most urgent track; empty without a guarded set
  double margin = std::numeric_limits<double>::infinity();   ///< its GuardedSet::VerticalMargin, m
  double urgency = std::numeric_limits<double>::infinity();  ///< margin / relative speed, s
  double heading = 0.0;       ///< optimal acceleration heading theta*, rad from north toward east
  double acceleration = 0.0;  ///< a*, m/s^2 (a_max when inside, else 0)
  double range = std::numeric_limits<double>::infinity();  ///< horizontal range to it, m
  /// The margin is the maneuvering set's (SafetyParams::maneuvering), the smaller. The heading
  /// is eq. 6's either way.
  bool maneuvering = false;
};

/// The horizontal specific force a maneuver asks of the thrust: its heading (rad from north)
/// and magnitude (m/s^2).
struct ManeuverForce {
  double heading = 0.0;
  double acceleration = 0.0;
};

/// The largest horizontal specific force full thrust gives while holding altitude, m/s^2:
/// sqrt((T_max / m)^2 - g^2) (sqrt(3) g, a tilt of 60 deg, for the paper's 2 m g).
double MaxManeuverForce(const dynamics::QuadrotorParams& quad);

/// The maneuver's force: `acceleration` along `heading`; with `compensate_drag` also the drag of
/// the air velocity, drag_per_mass (ct/m, 1/s) times the ground velocity (m/s, NE) plus
/// `wind_drag` (m/s^2, NE: what the waypoint controller learned of the wind's drag), its
/// magnitude cut to `max_force` (m/s^2; the direction kept). The hybrid controller's safety
/// mode and the WCERT search both fly this.
ManeuverForce ManeuverForceFor(double heading, double acceleration, bool compensate_drag, double drag_per_mass,
                               const Eigen::Vector2d& ground_velocity, const Eigen::Vector2d& wind_drag,
                               double max_force);

/// When a guarded set's rebuild may wait (SafetyController::OnReport, Maintain).
struct PutOff {
  Eigen::Vector2d own_position = Eigen::Vector2d::Zero();  ///< the ownship's position fix, m NE
  double horizon = 0.5;   ///< s until the next Maintain() at the latest
  double fix_jump = 0.0;  ///< m the fix can move beyond the vehicle's own motion meanwhile (GPS noise)
};

/// Keeps one track and one guarded set per intruder address. The guarded set of a track is
/// brought up to date for the track's current relative speed, rounded up to speed_quantum, at
/// its reports (the paper: "on a traffic report the avoid set is computed") or, when that was
/// put off because the intruder was far, at Maintain(); never while frozen (Freeze()).
/// The most urgent intruder is the one with the smallest margin per unit of relative speed
/// (the least time before its set is reached): it drives the maneuver.
class SafetyController {
 public:
  explicit SafetyController(const SafetyParams& params);

  /// Processes a report with the ownship velocity at its receipt (m/s, NE); the guarded set is
  /// rebuilt whenever the rounded relative speed changed. Returns what the report's track did
  /// with it (a rejected or skipped report changes no set) and the track's index.
  ReportResult OnReport(const dynamics::AdsbReport& report, const Eigen::Vector2d& own_velocity);
  /// The same, but a rebuild is put off while the intruder is too far from the ownship's fix to
  /// reach the old set or the new one before the next check (the range either set can span,
  /// Extent(), plus what the range can shrink by within put_off.horizon, plus the fix's jump,
  /// plus 50 m); Maintain(), called at least every horizon, builds it once it is near. Far away,
  /// both sets give a positive margin: the guards read the same sign either way.
  ReportResult OnReport(const dynamics::AdsbReport& report, const Eigen::Vector2d& own_velocity, const PutOff& put_off);
  /// Builds the put-off sets of the intruders near enough at time t (s), and those whose
  /// reaction time the ownship's air speed has changed; appends to `outside` (when given) the
  /// addresses whose new set was built outside the WCERT table's grid.
  void Maintain(double t, const Eigen::Vector2d& own_velocity, const PutOff& put_off,
                std::vector<std::uint32_t>* outside = nullptr);
  /// A bound on the range (m) from the intruder of any point of a guarded set for relative
  /// speed v (m/s), early-reaction time `reaction_time` (s) and inflation (m): the avoid set's
  /// (AvoidSetModel::Extent), plus v times the reaction time and the inflation; for a `widened`
  /// set (widen_separation), the widened set's plus v times the reaction time (which bounds the
  /// disk offset's too: K_h's extent grows by at least rho when r does).
  double Extent(double v, double reaction_time, double inflation, bool widened = false);
  /// The same at the fixed reaction time (SafetyParams::EffectiveReactionTime) and inflation.
  double Extent(double v) { return Extent(v, params_.EffectiveReactionTime(), params_.inflation); }
  /// While a maneuver avoids `address`, its guarded set is kept as it is on reports: the maneuver
  /// sweeps the relative speed (a rebuild per speed_quantum), and no guard reads that set then
  /// ("retarget" and "clear" look at the others').
  void Freeze(std::uint32_t address) { frozen_ = address; }
  /// No maneuver: the next report or Maintain() brings the frozen set up to date (a discrete
  /// update, where the simulator sees a jump of the guards).
  void Unfreeze() { frozen_.reset(); }
  /// The address whose set is frozen; empty when none is.
  std::optional<std::uint32_t> frozen() const { return frozen_; }
  /// The ownship's vertical state from now on: the vertical screening (SafetyParams::vertical)
  /// needs it; until it is given, every intruder is a threat.
  void SetOwnVertical(const OwnVertical& own) { own_vertical_ = own; }
  /// The ownship's horizontal acceleration from now on, m/s^2 (its magnitude; what an IMU
  /// gives): the sets built from now on take their reaction time for a start out of trim at it
  /// (SafetyParams::out_of_trim_tables). Until it is given: 0, in trim. Not finite: beyond
  /// every table.
  void SetOwnAcceleration(double acceleration) { own_acceleration_ = acceleration; }
  double own_acceleration() const { return own_acceleration_; }
  /// Removes the tracks stale at `t` and appends their addresses to `dropped`.
  void DropStale(double t, std::vector<std::uint32_t>& dropped);

  /// The decision for the ownship at horizontal position `own_position` (m, NE) and velocity
  /// (m/s) at time t (s). Allocation-free.
  SafetyDecision Decide(double t, const Eigen::Vector2d& own_position,
                        const Eigen::Vector2d& own_velocity) const;
  /// The smallest guarded-set margin over all intruders, m (a large positive number without
  /// tracks): the witness of the position -> safety transition. Allocation-free.
  double Margin(double t, const Eigen::Vector2d& own_position, const Eigen::Vector2d& own_velocity) const;
  /// The same over every intruder but `address` (the one a maneuver is avoiding).
  double MarginExcept(std::uint32_t address, double t, const Eigen::Vector2d& own_position,
                      const Eigen::Vector2d& own_velocity) const;
  /// The maneuvering set's margin (m) of track i at time t with the reaction time and inflation a
  /// set rebuilt now would get (at the current relative and air speeds), not the frozen set's:
  /// what the conflict guard will read once a maneuver ends. -infinity when the maneuvering set
  /// does not guard track i or its tables do not hold the state. Allocation-free.
  double ManeuveringMarginNow(std::size_t i, double t, const Eigen::Vector2d& own_position,
                              const Eigen::Vector2d& own_velocity) const;
  /// The smallest margin (m) by which the predicted return `path`, started at time t (s) from
  /// the ownship's GPS fix, keeps clear of every threat intruder's guarded set (and, where it
  /// guards one, the maneuvering set), each intruder flown on along its track: the samples
  /// before the settled one against one set for the largest relative speed on them (rounded up
  /// to kReturnSpeedStep) with the reaction time and inflation of the largest ground speed on
  /// them (sets grow with all three) and the largest acceleration on them, the ownship's now
  /// included (SetOwnAcceleration, out_of_trim_tables: a conflict on the way back starts a
  /// maneuver out of trim), the settled sample against the set a rebuild there would give (the
  /// one the conflict guard will read in cruise, at PredictedReturn::kSettledAcceleration). A large positive number without
  /// tracks. Builds the sets it needs (cached as the others are); allocation-free once they are.
  double ReturnMargin(double t, const control::PredictedReturn& path);
  static constexpr double kReturnSpeedStep = 5.0;  ///< m/s
  /// Horizontal range to track `i` at time t, m.
  double RangeTo(std::size_t i, double t, const Eigen::Vector2d& own_position) const;

  /// Eq. 9: desired roll and pitch that give acceleration a along `heading` (rad from north) at
  /// the current yaw psi: a_x = a cos(theta* - psi), a_y = a sin(theta* - psi),
  /// theta_d = -atan2(a_x, g), phi_d = atan2(a_y, g); yaw held at `yaw_reference`; rates and
  /// accelerations zero (a step the attitude controller tracks).
  /// With `exact`, the exact inverse of the ZYX thrust direction for vertical equilibrium instead
  /// (as the waypoint controller does): theta_d = atan2(-a_x, g), phi_d = atan2(a_y cos(theta_d), g).
  /// Eq. 9 treats the axes separately, so its force is off in heading and size when both angles
  /// are large (at 45 deg of heading and 14 m/s^2: 9.9 deg and 23 %, at vertical equilibrium).
  control::AttitudeReference AttitudeFor(double heading, double acceleration, double yaw,
                                          double yaw_reference, bool exact = false) const;

  /// Index of the track of `address`; empty if there is none.
  std::optional<std::size_t> FindTrack(std::uint32_t address) const;
  std::size_t track_count() const { return tracks_.size(); }
  const IntruderTrack& track(std::size_t i) const { return tracks_[i].track; }
  const reach::GuardedSet* guarded_set(std::size_t i) const { return tracks_[i].set.get(); }
  /// The estimated relative speed (m/s) at which track i's set was last built or found still
  /// conservative (its rounded speed unchanged): the set's speed is at least this. A put-off or
  /// frozen update leaves it as it was. 0 before the set is built.
  double confirmed_speed(std::size_t i) const { return tracks_[i].confirmed_speed; }
  /// Whether the maneuvering set guards track i (SafetyParams::UsesManeuveringSet of its category).
  bool maneuvering_guarded(std::size_t i) const {
    return params_.UsesManeuveringSet(tracks_[i].track.emitter_category());
  }
  /// Whether track i is a threat in the vertical (see VerticalParams), as last screened at a
  /// report or Maintain(): the decision, the margins and the guards ignore the others. A
  /// frozen track stays a threat until its maneuver ends.
  bool threat(std::size_t i) const { return tracks_[i].threat; }
  /// Whether track i's current set was built outside the WCERT table's grid.
  bool outside_envelope(std::size_t i) const { return tracks_[i].outside; }
  /// How many sets were built outside the WCERT table's grid so far.
  long outside_envelope_builds() const { return outside_builds_; }
  const reach::AvoidSetModel& avoid_set() const { return *avoid_; }
  const SafetyParams& params() const { return params_; }

 private:
  struct Entry {
    IntruderTrack track;
    std::shared_ptr<const reach::GuardedSet> set;
    double set_speed = -1.0;  // the rounded speed the set was built for, m/s
    double confirmed_speed = 0.0;  // see confirmed_speed()
    bool outside = false;          // see outside_envelope()
    bool threat = true;            // see threat()
  };
  // Whether `track`, at `range` (m; not finite: unknown) and relative speed `speed` (m/s),
  // is or can become a vertical threat within the horizon at time t (VerticalParams).
  bool VerticalThreat(const IntruderTrack& track, double t, double range, double speed) const;
  // The set for a rounded speed and reaction time, built once per controller: a track whose
  // speed estimate wanders across a quantum boundary and back reuses what it had (at most
  // kCacheSize sets).
  std::shared_ptr<const reach::GuardedSet> SetFor(double rounded_speed, double reaction_time, double inflation,
                                                  bool widened);
  static constexpr std::size_t kCacheSize = 64;
  // The avoid set widened by `inflation` (m), made once per inflation (widen_separation).
  const reach::AvoidSetModel& Widened(double inflation);
  // Rebuilds e's set if its rounded relative speed for `own_velocity`, or the reaction time
  // for it, changed, unless it is frozen or the intruder at `range` (m; not finite: not known,
  // build) is too far for either set (see PutOff). Returns whether a set was built outside the
  // table's grid.
  // Screens it in the vertical first (at time t).
  bool UpdateSet(Entry& e, double t, const Eigen::Vector2d& own_velocity, double range, const PutOff& put_off);
  reach::RelativeState Relative(const Entry& e, double t, const Eigen::Vector2d& own_position,
                                const Eigen::Vector2d& own_velocity) const;
  // What a set built now for relative speed `speed` (m/s) at `own_velocity`, with the track's
  // 1-sigma radius `track_sigma` (m) and the ownship accelerating at `acceleration` (m/s^2; what
  // SetOwnAcceleration gave, for a set built now), gets: the speed rounded up to speed_quantum, its reaction
  // time, its inflation (m) and whether it is widened (widen_separation) or the disk offset.
  struct SetTerms {
    double rounded;
    WcertBound reaction;
    double inflation;
    bool widened;
  };
  SetTerms TermsFor(double speed, const Eigen::Vector2d& own_velocity, double track_sigma, double acceleration) const;
  // The same for an already rounded speed (m/s), air-speed bound (m/s), inflation (m) and the
  // ownship's acceleration (m/s^2).
  SetTerms TermsAt(double rounded_speed, double airspeed, double inflation, double acceleration) const;
  // The maneuvering set's margin of e at time t with this reaction time (s) and inflation (m).
  reach::ManeuveringMargin TubeMargin(const Entry& e, double t, const Eigen::Vector2d& own_position,
                                      const Eigen::Vector2d& own_velocity, double reaction_time, double inflation) const;
  // The smaller margin (m) at time t of `set`, built for e, and, where it guards e, the
  // maneuvering set's with that set's reaction time and inflation (then `maneuvering`, if given,
  // says whether the latter was the smaller).
  double SetMargin(const Entry& e, const reach::GuardedSet& set, double t, const Eigen::Vector2d& own_position,
                   const Eigen::Vector2d& own_velocity, bool* maneuvering = nullptr) const;
  // The same for e's own set.
  double EntryMargin(const Entry& e, double t, const Eigen::Vector2d& own_position, const Eigen::Vector2d& own_velocity,
                     bool* maneuvering = nullptr) const {
    return SetMargin(e, *e.set, t, own_position, own_velocity, maneuvering);
  }

  SafetyParams params_;
  std::shared_ptr<const reach::AvoidSetModel> avoid_;
  std::vector<Entry> tracks_;
  std::map<std::array<double, 4>, std::shared_ptr<const reach::GuardedSet>> cache_;
  std::map<double, std::shared_ptr<const reach::AvoidSetModel>> widened_;
  std::optional<std::uint32_t> frozen_;
  long outside_builds_ = 0;
  std::optional<OwnVertical> own_vertical_;
  double own_acceleration_ = 0.0;  // m/s^2, see SetOwnAcceleration()
};

}  // namespace heliguard::safety
