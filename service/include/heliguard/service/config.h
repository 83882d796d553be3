// The live service's configuration file (TOML): every key carries its unit in its name, every
// value is checked, unknown keys are errors.
#pragma once

#include <heliguard/live/service.h>

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace heliguard::service {

/// A configuration that cannot be used: the message names the file, the key, its value and the
/// valid range (or the TOML syntax error with its line).
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The defaults a configuration starts from: heliguard's configuration of the safety logic
/// (the drag-compensating maneuver, the checked exit, the widened sets, eq. 6's heading checked
/// under drag, the vertical screening), the ADS-B latency added to the reaction time (a live
/// report's age is not known), the paper's quadrotor, and the ports of a Stratux and of a
/// companion's MAVLink link. It names no WCERT table and no waypoint: a file must.
live::ServiceParams DefaultServiceParams();

/// Parses a configuration; keys left out keep DefaultServiceParams()' values. Files it names
/// (WCERT tables) are relative to `source`'s folder. Layout (all optional but the table and,
/// with checked_exit, the waypoint):
///   [inputs]    gdl90_listen = "0.0.0.0:4000" ("" for none)   mavlink_listen = "0.0.0.0:14550"
///               own_address = 0xA1B2C3   (the ownship's transponder: its reports are not traffic)
///   [outputs]   autopilot = "127.0.0.1:14555"   system_id = 1   heartbeat_period_s = 1.0
///               setpoint_period_s = 0.05   collision_period_s = 1.0
///   [service]   tick_period_s = 0.02   status_period_s = 1.0   max_datagrams_per_wake = 64
///               track_check_period_s = 0.5
///   [ownship]   stale_after_s = 1.0   velocity_fresh_for_s = 0.5   gps_sigma_m = 5.0
///               acceleration_window_s = 0.2   (the velocity's change over it is the acceleration)
///               reference_latitude_deg, reference_longitude_deg, reference_height_m (all three
///               or none: the NED origin; none: the first fix)
///   [autopilot] lost_after_s = 3.0   system_id = 1 (absent: the first autopilot heard)
///   [mission]   waypoint_latitude_deg, waypoint_longitude_deg, waypoint_height_m (all three)
///               cruise_speed_mps = 28.3   (the autopilot's, for the exit check's prediction)
///   [safety]    the scenario files' keys: max_acceleration_mps2, min_separation_m, wcert_s,
///               wcert_table, widened_wcert_tables, out_of_trim_wcert_tables, max_latency_s,
///               inflation_m, stale_after_s, innovation_gate, compensate_drag, checked_exit, return_margin_m,
///               widen_separation, drag_limited_heading, heading_margin_m, wind_bound_mps,
///               vertical, vertical_threshold_m, vertical_rate_margin_mps,
///               vertical_horizon_margin_s, pressure_uncertainty_m (sim/scenario_file.h)
live::ServiceParams ParseConfig(std::string_view toml_text, const std::string& source);
/// Reads and parses a file; throws ConfigError if it cannot be read.
live::ServiceParams LoadConfig(const std::filesystem::path& path);

}  // namespace heliguard::service
