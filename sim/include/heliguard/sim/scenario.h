// Encounter scenarios: the mission, the air, the intruders, the link and the safety settings,
// and running one (with its no-helicopter baseline).
#pragma once

#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/dynamics/intruder.h>
#include <heliguard/sim/hybrid_controller.h>

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include <string>
#include <vector>

namespace heliguard::sim {

/// One intruder on a straight line at constant speed (the paper's assumption).
struct IntruderSpec {
  std::string callsign = "HELI1";
  std::uint32_t address = 0xA00001;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< at t = 0, m
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  ///< m/s
  bool pressure_altitude = false;  ///< its reports carry barometric altitude (AdsbReport::pressure_altitude)
  std::uint8_t emitter_category = dynamics::kEmitterNoInformation;  ///< its reports' (AdsbReport::emitter_category)
};

/// An intruder flying a recorded track (from a traffic file: see heliguard::traffic and
/// examples/encounter --traffic). Shared, so that copies of a scenario do not copy the track.
struct RecordedIntruderSpec {
  std::string callsign;
  std::uint32_t address = 0;
  std::shared_ptr<const dynamics::RecordedTrack> track;
  bool pressure_altitude = false;  ///< its reports carry barometric altitude (AdsbReport::pressure_altitude)
  /// Reports recorded off the aircraft's motion (traffic::AircraftTrack::outliers): heard by
  /// the ownship at their time, with their recorded position (DeliverReports), but not flown.
  std::vector<dynamics::TrackSample> outliers{};
  std::uint8_t emitter_category = dynamics::kEmitterNoInformation;  ///< its reports' (AdsbReport::emitter_category)
};

/// Recorded traffic a scenario names; the scenario itself does not read it (the encounter
/// program does, with heliguard::traffic, into Scenario::recorded_intruders).
struct TrafficSource {
  std::string file;    ///< empty: none; relative paths are relative to the scenario file
  std::string format;  ///< "gdl90", "mavlink", "opensky" or "daa"; empty: from the file name
  /// NED origin: latitude (deg), longitude (deg), height (m); empty: the ownship's first report
  /// (a .daa file's first aircraft, a GDL90 Ownship Report), else the first traffic report.
  std::optional<Eigen::Vector3d> reference;
  std::optional<double> start_time;  ///< file time (s) that becomes t = 0; empty: the earliest report
  double max_gap = 30.0;             ///< s; a longer silence breaks a track
};

/// One intruder's true motion, whichever kind it is.
struct IntruderTruth {
  std::uint32_t address = 0;
  std::string callsign;
  std::shared_ptr<const dynamics::Intruder> motion;
  bool pressure_altitude = false;                 ///< its reports' altitude is barometric
  std::vector<dynamics::TrackSample> outliers{};  ///< RecordedIntruderSpec::outliers
  std::uint8_t emitter_category = dynamics::kEmitterNoInformation;  ///< its reports' (AdsbReport::emitter_category)
};

/// A whole encounter, SI units. Fig6Scenario() gives the paper's Fig. 6.
struct Scenario {
  std::string name = "custom";
  Eigen::Vector3d start_ned = Eigen::Vector3d::Zero();     ///< m
  /// Ground velocity at t = 0 (level attitude), m/s: zero is a start from rest (Fig. 6); a
  /// campaign starts its quadrotor already on its delivery leg.
  Eigen::Vector3d start_velocity_ned = Eigen::Vector3d::Zero();
  Eigen::Vector3d waypoint_ned = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();      ///< m/s
  double duration = 60.0;  ///< simulated time, s, > 0
  HybridParams hybrid;     ///< vehicle, controllers, safety (a_max, r_min, WCERT, ...), GPS
  dynamics::AdsbLinkParams link;
  std::vector<IntruderSpec> intruders;
  std::vector<RecordedIntruderSpec> recorded_intruders;
  TrafficSource traffic;
  /// Optional WCERT table (its .json file, from wcert_table): each guarded set then takes its
  /// reaction time from it when it is built (SafetyParams::wcert_table).
  std::string wcert_table;
  /// Optional WCERT tables for separations above r_min (their .json files), for the sets
  /// SafetyParams::widen_separation widens (SafetyParams::widened_wcert_tables); only with
  /// wcert_table.
  std::vector<std::string> widened_wcert_tables;
  /// Optional WCERT tables for maneuvers that start out of trim (their .json files), for the
  /// sets built while the ownship accelerates (SafetyParams::out_of_trim_tables); only with
  /// wcert_table.
  std::vector<std::string> out_of_trim_tables;
  /// The wind speed the safety logic assumes at most (SafetyParams::wind_bound, which the
  /// runner sets from this), m/s; empty: the scenario's own wind speed, as a forecast that is right.
  std::optional<double> wind_bound;

  /// A bound on the closing speed, m/s: cruise speed plus the fastest intruder's horizontal
  /// speed (for a recorded one, its fastest segment within the run). For the far range of an
  /// early stop (FarRange), not for the safety logic.
  double WorstClosingSpeed() const;

  /// Every intruder: the constant-velocity ones, then the recorded ones.
  std::vector<IntruderTruth> Intruders() const;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// The paper's Fig. 6: take-off at the origin for (500, 500, -100) m at up to 28.3 m/s, a
/// helicopter at 70 m/s head-on along the same diagonal, a_max 14 m/s^2, wind (-10, -10, 0) m/s,
/// 5 m GPS error on both vehicles, WCERT 0.1 s and no link delay (the paper's 21.8 m case).
/// The helicopter starts at (550, 550) m: the conflict then begins 6.8 s into the flight with the
/// 0.6 s WCERT this model needs (7.3 s at the paper's 0.1 s), near the paper's 6.7 s.
Scenario Fig6Scenario();

/// Fig. 6's mission, air and helicopter flown with heliguard's own configuration, the encounter
/// program's default: the drag-compensating maneuver, every guarded set's reaction time from
/// the flight-condition table `wcert_table` (its .json file; the shipped one is
/// campaign/data/wcert/wcert_ri_drag.json), the envelope protection, the vertical screening,
/// the checked exit and the sets widened for the estimate's error, with reaction times from
/// `widened_wcert_tables` (the shipped one is campaign/data/wcert/widened/wcert_ri_drag.json;
/// without them every set is the disk offset) and, for the sets built while the ownship
/// accelerates, from `out_of_trim_tables` (the shipped ones are in
/// campaign/data/wcert/out_of_trim; without them every start is taken as in trim); 90 s, for the
/// delivery to end after a maneuver.
Scenario HeliguardScenario(const std::string& wcert_table, const std::vector<std::string>& widened_wcert_tables = {},
                           const std::vector<std::string>& out_of_trim_tables = {});

/// `scenario` with the paper's configuration instead of its own: the paper's maneuver (no drag
/// compensation), the fixed WCERT 0.1 s, no table, no envelope protection, horizontal only.
Scenario WithPapersConfiguration(Scenario scenario);

/// A volume about the ownship, as the detect-and-avoid standards define their events: an
/// intruder is inside while it is less than `horizontal` away horizontally and, at the same
/// time, less than `vertical` above or below, m.
struct Cylinder {
  double horizontal = 0.0;
  double vertical = 0.0;
};
/// ASTM F3442/F3442M-23's near mid-air collision for small drones: 500 ft horizontally, 100 ft
/// vertically.
inline constexpr Cylinder kNearMidAirCollision{152.4, 30.48};
/// The same standard's well clear for small drones: 2000 ft horizontally, 250 ft vertically.
inline constexpr Cylinder kWellClear{609.6, 76.2};

/// What happened in a run.
struct EncounterResult {
  /// Smallest horizontal distance to any intruder while its motion is known, m (infinite if
  /// no intruder was ever in the air during the run).
  double min_separation = 0.0;
  double min_separation_time = 0.0;  ///< s
  double min_separation_3d = 0.0;    ///< smallest 3-D distance, m
  /// An intruder inside kNearMidAirCollision, and inside kWellClear (its loss), at a measured
  /// instant (every integration step, or every RunOptions::sample_period) while its motion is
  /// known.
  bool near_mid_air_collision = false;
  bool well_clear_lost = false;
  struct Activation {
    double on = 0.0, off = -1.0;  ///< s; off < 0: still active at the end
  };
  std::vector<Activation> activations;
  double flight_time = -1.0;           ///< first time within 1 m of the waypoint and below 0.5 m/s, s (-1: never)
  double baseline_flight_time = -1.0;  ///< same mission without intruders, s
  bool separation_violated = false;    ///< min_separation < r_min
  long reports_delivered = 0;
  long reports_rejected = 0;  ///< inconsistent with their track, not used (IntruderTrack)
  long track_restarts = 0;    ///< tracks restarted from two reports that agree with each other
  long velocity_flags = 0;    ///< times a track's reported velocity disagreed with its positions
  long outside_envelope = 0;  ///< guarded sets built outside the WCERT table's grid (WcertTable::Bound)
  /// Seconds spent in each mode (by name) during the run, the user's modes included.
  std::map<std::string, double> time_in_mode;
  /// The smallest horizontal separation to each intruder, in Scenario::Intruders() order.
  struct IntruderSeparation {
    std::uint32_t address = 0;
    std::string callsign;
    double min_separation = std::numeric_limits<double>::infinity();  ///< m (infinite: never in the air)
    double min_separation_time = 0.0;                                   ///< s
  };
  std::vector<IntruderSeparation> per_intruder;
};

/// The quadrotor's state at t = 0: at start_ned, level, moving at start_velocity_ned.
dynamics::QuadrotorState StartState(const Scenario& scenario);

/// Hears every intruder of `truth` through the scenario's ADS-B link (independent noise per
/// aircraft) for the whole run: the reports, aircraft after aircraft, each's in the order the
/// link gives them. Each recorded outlier within the run is heard at its time: the link's
/// report of that time gets its recorded position, or, when the link gives none then, one more
/// report is heard (the aircraft's velocity then, the link's latency).
std::vector<dynamics::AdsbReport> HeardReports(const Scenario& scenario, const std::vector<IntruderTruth>& truth);
/// Delivers HeardReports() to `controller` (after Start()), in that order; returns how many.
long DeliverReports(const Scenario& scenario, const std::vector<IntruderTruth>& truth, HybridController& controller);

/// Whether the quadrotor is arrived: within `radius` m of `waypoint` and slower than `speed` m/s.
bool Arrived(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity, const Eigen::Vector3d& waypoint,
             double radius = 1.0, double speed = 0.5);

/// The time at which a trajectory first arrives (within `radius` m of `waypoint`, slower than
/// `speed` m/s), or -1.
double ArrivalTime(const automaton::Trajectory& trajectory, const Eigen::Vector3d& waypoint,
                   double radius = 1.0, double speed = 0.5);

}  // namespace heliguard::sim
