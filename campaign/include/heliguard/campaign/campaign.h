// Monte Carlo safety campaigns: encounter i is a pure function of (campaign seed, i); each is
// flown with the full 6-DOF hybrid controller and reduced to one result row.
#pragma once

#include <heliguard/campaign/encounter_model.h>
#include <heliguard/campaign/statistics.h>
#include <heliguard/safety/wcert_table.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario.h>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace heliguard::campaign {

/// Where the helicopters come from.
enum class ModelKind {
  kAssumption,  ///< the paper's: constant heading and speed
  kRotorcraft,  ///< tracks sampled from the MIT LL rotorcraft encounter model (they turn, climb, change speed)
};
const char* ModelName(ModelKind m);
ModelKind ParseModel(const std::string& name);  ///< "assumption" or "rotorcraft"; std::invalid_argument otherwise

/// Rotorcraft samples are kept below this speed (165 kt, the model repository's rotorcraft
/// limit), m/s.
inline constexpr double kRotorcraftMaxSpeed = 165.0 * 1852.0 / 3600.0;

/// Encounters start with the aircraft at least this far apart, and twice r_min, m (the geometry
/// is drawn again otherwise: a slow overtake drawn to pass at cpa_time could start inside r_min).
inline constexpr double kMinStartRange = 200.0;

/// A uniform range [lo, hi].
struct Range {
  double lo = 0.0, hi = 0.0;
};

/// What a campaign draws, and how it flies. Every range is sampled uniformly, independently
/// per encounter. Defaults in the comments.
struct CampaignParams {
  ModelKind model = ModelKind::kAssumption;
  std::uint64_t seed = 1;
  Range helicopter_speed{10.0, 70.0};   ///< m/s (assumption model; rotorcraft speeds come from the model)
  Range relative_course{-180.0, 180.0}; ///< deg, helicopter course minus the quadrotor's
  Range miss_distance{-100.0, 100.0};   ///< m, signed lateral distance at the closest point of the undisturbed paths
  Range cpa_time{15.0, 25.0};           ///< s after the start, when the undisturbed paths are closest
  Range quad_speed{5.0, 28.3};          ///< m/s, the delivery leg's cruise speed (28.3: the paper's)
  Range latency{0.0, 2.0};              ///< s, ADS-B latency
  Range position_sigma{0.0, 5.0};       ///< m, GPS error of both aircraft's positions
  Range wind_speed{0.0, 10.0};          ///< m/s, from a uniform direction
  Range max_acceleration{5.0, 15.0};    ///< a_max, m/s^2
  /// m, the helicopter's height above the quadrotor at the closest point of the undisturbed
  /// paths (with `vertical`; drawn after the rest, so that a campaign without it draws the same).
  Range vertical_miss{-200.0, 200.0};
  /// Vertical geometry, and the safety logic's vertical screening (safety::VerticalParams) on:
  /// the helicopter passes vertical_miss above the quadrotor, level (assumption model) or
  /// flying the sampled track's climbs and descents (rotorcraft model). Off: both at one altitude.
  bool vertical = false;
  double altitude = 100.0;              ///< m above the origin, the quadrotor's leg (and the helicopter's)
  /// r_min, m: the separation the safety logic keeps and a row's violation is measured against
  /// (the paper's 20 m; ASTM F3442's NMAC distance is 152.4 m). The WCERT table and the
  /// maneuvering set must be for the same r_min.
  double min_separation = 20.0;
  double after_cpa = 15.0;              ///< s of leg left after the closest approach at the nominal speed
  double margin = 40.0;                 ///< s simulated beyond the nominal arrival (detour and final approach)
  safety::LatencyMode latency_mode = safety::LatencyMode::kPropagateByAge;
  /// The reaction time: looked up in this table at (a_max, worst closing speed, cruise plus wind
  /// speed) unless `kinematic` (the closed-form boundary alone: WCERT 0, no inflation). A table
  /// of the paper's case (at rest alone, WcertGrid::s_max = 0) is looked up at rest whatever the
  /// cruise, as the paper does; a flight-condition table must cover the air speeds.
  std::shared_ptr<const safety::WcertTable> wcert_table;
  /// safety::SafetyParams::widened_wcert_tables: the reaction times of the sets widened for
  /// r_min + inflation (widen_separation); a set none covers is the disk offset.
  std::vector<std::shared_ptr<const safety::WcertTable>> widened_wcert_tables;
  /// safety::SafetyParams::out_of_trim_tables: the reaction times of the sets built while the
  /// ownship accelerates; empty: every start is taken as in trim.
  std::vector<std::shared_ptr<const safety::WcertTable>> out_of_trim_tables;
  bool kinematic = false;
  /// The guarded sets' position-uncertainty radius, m: the larger of `inflation` and
  /// `inflation_sigmas` times the encounter's drawn position sigma (0 when kinematic). The noise
  /// is Gaussian, not bounded: a fixed 5 m covers one sigma at the top of the default range.
  /// 3 sqrt(2): three sigma of the relative position, whose error is the difference of the two
  /// aircraft's independent errors of sigma each.
  double inflation = 5.0;
  double inflation_sigmas = 3.0 * 1.4142135623730951;
  /// safety::SafetyParams::risk_budget: in (0, 1), the sets are inflated instead by the radius the
  /// relative-position error (the ownship's GPS at the drawn sigma, the track's own covariance)
  /// exceeds with this probability, at least `inflation`; 0: the fixed rule above.
  double risk_budget = 1e-3;
  /// s: the ownship's GPS error is a Gauss-Markov process of this correlation time
  /// (sim::HybridParams::gps_correlation_time; 0: white, a new error each fix).
  double gps_correlation_time = 60.0;
  /// s, the RK4 step of the 6-DOF plant: one per 500 Hz controller tick (the motor speeds are
  /// held over it anyway). Against 1 ms, the first 400 encounters' separations differ by at most
  /// 24 um and their activations not at all.
  double step = 0.002;
  /// m/s: guarded sets are built for the relative speed rounded up to this (conservative: the
  /// boundary rises with speed); coarser than a single encounter's 0.5 m/s, because a
  /// maneuvering quadrotor sweeps its relative speed and every new value is a set build.
  double speed_quantum = 2.0;
  /// safety::SafetyParams::compensate_drag: on by default (the closed form's "cruise velocity
  /// plus a_max" then holds in cruise and wind); off flies the paper's maneuver. The WCERT table
  /// must have been computed for the same maneuver.
  bool compensate_drag = true;
  /// safety::SafetyParams::checked_exit: on by default (a maneuver ends once the waypoint
  /// controller's predicted return keeps clear of every guarded set); off: the paper's exit rule.
  bool checked_exit = true;
  /// safety::SafetyParams::widen_separation: on by default (each set inflated by widening r,
  /// and the maneuver's heading for the widened r); off: the disk offset.
  bool widen_separation = true;
  /// safety::SafetyParams::drag_limited_heading: on by default (eq. 6's heading replaced where
  /// the drag-limited point mass says it would not pass clear); off: eq. 6 always.
  bool drag_limited_heading = true;
  std::shared_ptr<const EncounterModel> rotorcraft;  ///< required for kRotorcraft
  /// The helicopters (rotorcraft in both models) also guarded by this maneuvering set
  /// (safety::SafetyParams::maneuvering); empty: the closed form alone. Its tables are for one
  /// a_max: max_acceleration must be that single value, and latency_mode kPropagateByAge.
  std::shared_ptr<const reach::ManeuveringAvoidSet> maneuvering;
  /// The user's modes and transitions, added to every controller the campaign flies (see
  /// sim::ControllerSetup). Code, not data: the results file's resume identity does not
  /// cover it, so a campaign with a set-up needs its own output directory.
  sim::ControllerSetup setup{};
  /// Also fly every encounter unmitigated (the same draw, no report heard: no avoidance), for
  /// the risk ratio: each row then holds both flights' near mid-air collision and well clear.
  bool fly_unmitigated = false;

  /// Throws std::invalid_argument naming a range that is empty, reversed or out of bounds, a
  /// missing table or model, or a range the table does not cover.
  void Validate() const;
};

/// Overrides ranges of `params` from text "name=lo,hi;name=lo,hi" (names as the fields:
/// helicopter_speed, relative_course, ...; an empty text changes nothing). Throws
/// std::invalid_argument naming an item that is not NAME=LO,HI with a known name and finite
/// numbers, or a name given twice. The ranges themselves are checked by Validate().
void ApplyRanges(const std::string& text, CampaignParams& params);

/// The geometry and settings drawn for one encounter.
struct EncounterDraw {
  long index = 0;
  std::uint64_t seed = 0;          ///< the encounter's own seed (from the campaign seed and i)
  double max_acceleration = 0.0;   ///< m/s^2
  double quad_speed = 0.0;         ///< m/s
  double quad_course = 0.0;        ///< deg
  double helicopter_speed = 0.0;   ///< m/s, at the closest approach
  double relative_course = 0.0;    ///< deg, at the closest approach
  double miss_distance = 0.0;      ///< m
  double cpa_time = 0.0;           ///< s
  double closing_speed = 0.0;      ///< m/s, |relative velocity| of the undisturbed paths at the closest approach
  double latency = 0.0;            ///< s
  double position_sigma = 0.0;     ///< m
  double wind_speed = 0.0;         ///< m/s
  /// s, the reaction time the table gives the undisturbed closing speed at the leg's air-speed
  /// bound (cruise plus wind); each guarded set takes its own as it is built (EncounterRow::reaction_time)
  double wcert = 0.0;
  double max_turn_rate = 0.0;      ///< deg/s, the helicopter's largest |turn rate| (0 in-assumption)
  double vertical_miss = 0.0;      ///< m, the helicopter above the quadrotor at the closest approach (0 without `vertical`)
  double max_vertical_rate = 0.0;  ///< m/s, the helicopter's largest |vertical rate| (0 level)
};

/// Encounter i of a campaign: what was drawn, the scenario to fly, the user's set-up.
struct Encounter {
  EncounterDraw draw;
  sim::Scenario scenario;
  sim::ControllerSetup setup{};
  bool fly_unmitigated = false;  ///< CampaignParams::fly_unmitigated
};
/// Pure in (params, i): the same encounter on every machine, rank and thread.
Encounter MakeEncounter(const CampaignParams& params, long index);
/// The seed of encounter i (EncounterDraw::seed), without drawing it.
std::uint64_t EncounterSeed(const CampaignParams& params, long index);

/// One encounter's result.
struct EncounterRow {
  EncounterDraw draw;
  double min_separation = 0.0;       ///< m, horizontal, sampled every 10 ms
  double min_separation_time = 0.0;  ///< s
  bool violation = false;            ///< min_separation < r_min
  int activations = 0;
  /// s to the waypoint, and the same leg without the helicopter; measured only for an
  /// encounter that used the safety mode (-1 otherwise, and -1 if not reached within the run).
  double flight_time = -1.0;
  double baseline_flight_time = -1.0;
  double navigation_delay = 0.0;     ///< s, flight_time - baseline_flight_time; 0 without activation (the route was never left)
  double min_separation_3d = 0.0;  ///< m, the smallest 3-D distance, sampled with the horizontal
  bool violation_3d = false;       ///< min_separation_3d < r_min: the aircraft within r_min of each other
  double reaction_time = 0.0;  ///< s, the largest early-reaction time of a set that was entered (0: none)
  int outside_envelope = 0;    ///< guarded sets built outside the WCERT table's grid
  /// ASTM F3442/F3442M-23's events (sim::kNearMidAirCollision, sim::kWellClear), sampled with
  /// the separation.
  bool near_mid_air_collision = false;
  bool well_clear_lost = false;
  /// The same encounter flown unmitigated (CampaignParams::fly_unmitigated): 1 if the event
  /// happened, 0 if not, -1 when not flown; its smallest horizontal separation, m (-1: not flown).
  int unmitigated_near_mid_air_collision = -1;
  int unmitigated_well_clear_lost = -1;
  double unmitigated_min_separation = -1.0;
  /// The largest error of the relative state the safety logic estimated at an activation (GPS
  /// fix and track against the true positions and velocities), as the error of the miss it
  /// predicts: position error plus velocity error times the time to the true closest approach,
  /// m; and that error over the inflation of the set entered: above 1, the noise went beyond
  /// what the set was inflated for; 0 without activation. A violation is the noise's when it is
  /// above 1, the logic's otherwise.
  double activation_error = 0.0;
  double activation_error_ratio = 0.0;
  /// At an activation the maneuver's heading (eq. 6 at the estimated state) was more than 90 deg
  /// from eq. 6's at the true state: the estimate's error put the ownship on the other side of
  /// the helicopter's path and the maneuver dodged the wrong way, an error the inflation, which
  /// covers the set's boundary, does not cover.
  bool side_flipped = false;
  /// At an activation the drag-limited prediction replaced eq. 6's heading
  /// (safety::SafetyParams::drag_limited_heading).
  bool heading_replaced = false;
  /// The violation's cause: noise beyond the inflation, noise within it that flipped the
  /// maneuver's side, or neither (the logic's).
  bool NoiseViolation() const { return violation && activation_error_ratio > 1.0; }
  bool SideFlipViolation() const { return violation && !NoiseViolation() && side_flipped; }
};

/// The campaign's sample period, s: the separation's error is below 1 cm at its closing speeds
/// (half a sample spacing of at most 1.2 m, squared, over 2 r_min).
inline constexpr double kSamplePeriod = 0.01;

/// Flies encounter `e` with sim::RunEncounter, sampled every kSamplePeriod and stopped early
/// once no intruder can come near again (sim::FarRange); after an activation the same leg
/// is flown alone, to its arrival, for the navigation delay.
EncounterRow Fly(const Encounter& e);
/// What a row leaves out, of the encounter's run (not of the baseline).
struct FlightDetails {
  std::vector<sim::ActivationRecord> activations;
  std::map<std::string, double> time_in_mode;  ///< s in each mode, by name
};
/// The same, also handing back the details.
EncounterRow Fly(const Encounter& e, FlightDetails& details);

/// The result file: a header line, then one line per encounter (any order), each ending in
/// '\n'. FormatRow writes fixed decimals, so that the same row is the same text everywhere.
std::string RowHeader();
std::string FormatRow(const EncounterRow& r);
/// Parses one line (without its newline); nullopt if it is not a complete row.
std::optional<EncounterRow> ParseRow(const std::string& line);

/// The campaign's figures.
struct Summary {
  long encounters = 0;
  long violations = 0;
  /// Of the violations, those where the estimated relative position at an activation was off by
  /// more than the set's inflation (EncounterRow::NoiseViolation); the rest are the logic's.
  long noise_violations = 0;
  long side_flip_violations = 0;  ///< of the others, those whose maneuver's side the noise flipped (SideFlipViolation)
  double violation_rate = 0.0;
  double rate_lower = 0.0, rate_upper = 1.0;  ///< 95 % Clopper-Pearson
  long violations_3d = 0;  ///< rows with violation_3d (the same as violations when both fly at one altitude)
  double rate_3d_lower = 0.0, rate_3d_upper = 1.0;  ///< 95 % Clopper-Pearson
  double min_separation_3d_min = 0.0;  ///< m
  long with_activation = 0;
  double min_separation_min = 0.0;
  std::vector<std::pair<double, double>> min_separation_quantiles;  ///< (q, m) at 0.001, 0.01, 0.05, 0.5
  double mean_navigation_delay = 0.0;       ///< s, over all encounters but those not arrived
  double mean_navigation_delay_active = 0.0;  ///< s, over those with an activation that arrived
  long not_arrived = 0;  ///< encounters with an activation whose quadrotor did not reach its waypoint within the run
  /// ASTM F3442/F3442M-23's near mid-air collisions and losses of well clear, with 95 %
  /// Clopper-Pearson intervals of their rates.
  long near_mid_air_collisions = 0;
  Interval near_mid_air_collision_rate;
  long well_clear_losses = 0;
  Interval well_clear_loss_rate;
  /// Over the rows also flown unmitigated (0: none, and the rest below is not set): the same
  /// events without avoidance, and the risk ratios, mitigated rate over unmitigated rate of the
  /// same encounters (RateRatio: a conservative 95 % interval).
  long unmitigated_encounters = 0;
  long unmitigated_near_mid_air_collisions = 0;
  Interval unmitigated_near_mid_air_collision_rate;
  long unmitigated_well_clear_losses = 0;
  Interval unmitigated_well_clear_loss_rate;
  Ratio near_mid_air_collision_risk_ratio;
  Ratio well_clear_risk_ratio;
};
/// Throws std::invalid_argument for no rows.
Summary Summarize(const std::vector<EncounterRow>& rows);

}  // namespace heliguard::campaign
