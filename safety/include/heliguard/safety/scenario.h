// Encounter scenarios: the mission, the air, the intruders, the link and the safety settings,
// and running one (with its no-helicopter baseline).
#pragma once

#include <heliguard/dynamics/adsb_link.h>
#include <heliguard/safety/hybrid_controller.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace heliguard::safety {

/// One intruder on a straight line at constant speed (the paper's assumption).
struct IntruderSpec {
  std::string callsign = "HELI1";
  std::uint32_t address = 0xA00001;
  Eigen::Vector3d position_ned = Eigen::Vector3d::Zero();  ///< at t = 0, m
  Eigen::Vector3d velocity_ned = Eigen::Vector3d::Zero();  ///< m/s
};

/// A whole encounter, SI units. Fig6Scenario() gives the paper's Fig. 6.
struct Scenario {
  std::string name = "custom";
  Eigen::Vector3d start_ned = Eigen::Vector3d::Zero();     ///< m
  Eigen::Vector3d waypoint_ned = Eigen::Vector3d::Zero();  ///< m
  Eigen::Vector3d wind_ned = Eigen::Vector3d::Zero();      ///< m/s
  double duration = 60.0;  ///< simulated time, s, > 0
  HybridParams hybrid;     ///< vehicle, controllers, safety (a_max, r_min, WCERT, ...), GPS
  dynamics::AdsbLinkParams link;
  std::vector<IntruderSpec> intruders;
  /// Optional WCERT table (its .json file, from wcert_table): the reaction time is then looked
  /// up at (a_max, worst head-on closing speed = cruise speed + fastest intruder).
  std::string wcert_table;

  /// The closing speed the table is looked up at, m/s.
  double WorstClosingSpeed() const;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// The paper's Fig. 6: take-off at the origin for (500, 500, -100) m at up to 28.3 m/s, a
/// helicopter at 70 m/s head-on along the same diagonal, a_max 14 m/s^2, wind (-10, -10, 0) m/s,
/// 5 m GPS error on both vehicles, WCERT 0.1 s and no link delay (the paper's 21.8 m case).
/// The helicopter starts at (550, 550) m: the conflict then begins 6.8 s into the flight with the
/// 0.6 s WCERT this model needs (7.3 s at the paper's 0.1 s), near the paper's 6.7 s.
Scenario Fig6Scenario();

/// What happened in a run.
struct EncounterResult {
  double min_separation = 0.0;       ///< smallest horizontal distance to any intruder, m
  double min_separation_time = 0.0;  ///< s
  double min_separation_3d = 0.0;    ///< smallest 3-D distance, m
  struct Activation {
    double on = 0.0, off = -1.0;  ///< s; off < 0: still active at the end
  };
  std::vector<Activation> activations;
  double flight_time = -1.0;           ///< first time within 1 m of the waypoint and below 0.5 m/s, s (-1: never)
  double baseline_flight_time = -1.0;  ///< same mission without intruders, s
  bool separation_violated = false;    ///< min_separation < r_min
  long reports_delivered = 0;
};

/// Runs `scenario` (and, if `with_baseline`, the same mission without intruders for
/// baseline_flight_time). The controller is left at the end of the run for the caller's outputs.
EncounterResult RunScenario(const Scenario& scenario, std::unique_ptr<HybridController>& controller,
                            bool with_baseline = true);

/// The time at which a trajectory first arrives (within `radius` m of `waypoint`, slower than
/// `speed` m/s), or -1.
double ArrivalTime(const automaton::Trajectory& trajectory, const Eigen::Vector3d& waypoint,
                   double radius = 1.0, double speed = 0.5);

}  // namespace heliguard::safety
