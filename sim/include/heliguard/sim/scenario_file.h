// Scenario files (TOML): every key carries its unit in its name, every value is checked.
#pragma once

#include <heliguard/sim/scenario.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace heliguard::sim {

/// A scenario file that cannot be used: the message names the file, the key, its value and the
/// valid range (or the TOML syntax error with its line).
class ScenarioError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses a scenario; keys left out keep the values of `base` (the paper's Fig6Scenario(), or
/// the encounter program's HeliguardScenario()). Unknown keys are errors. A [safety] wcert_s
/// without a wcert_table flies that fixed reaction time (a base's table is dropped), and
/// wcert_table = "" flies none.
/// Layout (all optional):
///   name = "..."                 duration_s = 60.0
///   [mission]  start_ned_m = [x, y, z]   waypoint_ned_m = [x, y, z]   cruise_speed_mps = 28.3
///   [air]      wind_ned_mps = [x, y, z]
///   [sensors]  gps_sigma_m = 5.0   gps_rate_hz = 5.0   gps_correlation_time_s = 0 (white)   seed = 1
///   [adsb]     rate_hz = 2.0   latency_s = 0.0   drop_probability = 0.0   position_sigma_m = 5.0
///              latency_mode = "propagate" | "add"   seed = 7
///              (with "add", latency_s above [safety] max_latency_s is an error: only
///              max_latency_s is added to the reaction time)
///   [safety]   max_acceleration_mps2 = 14.0   min_separation_m = 20.0   wcert_s = 0.1
///              max_latency_s = 2.0   inflation_m = 5.0   stale_after_s = 5.0   compensate_drag = false
///              checked_exit = false   return_margin_m = 5.0   (the maneuver ends once the predicted
///              return keeps this far clear of every guarded set: safety::SafetyParams)
///              widen_separation = false   (inflate by widening r_min, not by a disk offset)
///              drag_limited_heading = false   heading_margin_m = 5.0   (replace eq. 6's heading
///              where the drag-limited point mass says it would not pass clear, by a heading it
///              says passes this much wider)
///              widened_wcert_tables = ["r44.json"]   (tables for the widened sets' r_min + rho;
///              relative to this file; a file that sets wcert_s or wcert_table drops the base's)
///              out_of_trim_wcert_tables = ["a4.json"]   (tables for maneuvers that start while
///              the ownship accelerates; relative to this file; dropped with the widened ones)
///              risk_budget = 0   own_position_sigma_m = 5.0   (an inflation from the fix's and the
///              track's sigma that the error exceeds with this probability)
///              wcert_table = "wcert_ri_drag.json"   (relative to this file; each guarded set
///              then takes its reaction time from it, instead of wcert_s)
///              wind_bound_mps = 14.1   (the wind the safety logic assumes at most; default: [air]'s)
///              envelope_protection = false   envelope_margin_mps = 1.0   (the cruise capped so
///              that cruise plus wind stays within the table's air speeds)
///              vertical = false   vertical_threshold_m = 76.2   vertical_rate_margin_mps = 2.54
///              vertical_horizon_margin_s = 10   pressure_uncertainty_m = 300   (the vertical
///              screening: safety::VerticalParams)
///   [traffic]  file = "recorded.tlog"   (relative to this file)   format = "gdl90" | "mavlink" | "opensky"
///              reference_latitude_deg = 48.35   reference_longitude_deg = 11.78   reference_height_m = 450
///              (all three or none: the NED origin)   start_time_s = 1.7e9   max_gap_s = 30
///              (see TrafficSource; examples/encounter reads the file)
///   [[intruder]]  callsign = "HELI1"   address = 0xA00001   position_ned_m = [...]
///                 velocity_ned_mps = [...]   pressure_altitude = false   (its reports' altitude is
///                 barometric)   (any number; if present they replace Fig. 6's;
///                 address, position and velocity are required, the callsign defaults to the
///                 address in six hexadecimal digits, "A00001")
Scenario ParseScenario(std::string_view toml_text, const std::string& source_name,
                       const Scenario& base = Fig6Scenario());
/// Reads and parses a file; throws ScenarioError if it cannot be read.
Scenario LoadScenario(const std::filesystem::path& path, const Scenario& base = Fig6Scenario());

}  // namespace heliguard::sim
