// The service's TOML configuration, checked key by key. The only translation unit of the service
// that includes toml++.
#include <heliguard/service/config.h>

#include <heliguard/common/toml_reader.h>
#include <heliguard/safety/wcert_table.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace heliguard::service {
namespace {

using Reader = common::TomlReader<ConfigError>;
constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

// A "A.B.C.D:PORT" key; `optional`: "" clears it.
void EndpointKey(Reader& r, const std::string& table, const std::string& key, std::optional<live::Endpoint>& out,
                 bool optional) {
  if (!r.Find(table, key)) return;
  std::string text;
  r.String(table, key, text);
  if (text.empty() && optional) {
    out.reset();
    return;
  }
  try {
    out = live::Endpoint::Parse(text);
  } catch (const std::invalid_argument& e) {
    r.Fail(table + "." + key, std::string("= \"") + text + "\": " + e.what());
  }
}

// Three keys, all or none, into a geodetic point.
std::optional<traffic::Geodetic> GeodeticKeys(Reader& r, const std::string& table, const std::string& prefix) {
  double lat = kUnset, lon = kUnset, h = kUnset;
  r.Number(table, prefix + "latitude_deg", lat, -90.0, 90.0);
  r.Number(table, prefix + "longitude_deg", lon, -180.0, 180.0);
  r.Number(table, prefix + "height_m", h, -1e4, 1e5);
  const int given = std::isfinite(lat) + std::isfinite(lon) + std::isfinite(h);
  if (given == 0) return std::nullopt;
  if (given != 3) r.Fail(table + "." + prefix + "*", "must be given all three (latitude, longitude, height) or none");
  return traffic::Geodetic{lat, lon, h};
}

void SafetyKeys(Reader& r, safety::SafetyParams& s) {
  r.Number("safety", "max_acceleration_mps2", s.max_acceleration, 0.0, 100.0, true);
  r.Number("safety", "min_separation_m", s.min_separation, 0.0, 1e4, true);
  r.Number("safety", "wcert_s", s.reaction_time, 0.0, 60.0);
  r.Number("safety", "max_latency_s", s.max_latency, 0.0, 60.0);
  r.Number("safety", "inflation_m", s.inflation, 0.0, 1e3);
  r.Number("safety", "stale_after_s", s.track.stale_after, 0.0, 3600.0, true);
  r.Number("safety", "innovation_gate", s.track.innovation_gate, 0.0, 1e9, true);
  r.Bool("safety", "compensate_drag", s.compensate_drag);
  r.Bool("safety", "checked_exit", s.checked_exit);
  r.Number("safety", "return_margin_m", s.return_margin, 0.0, 1e3);
  r.Bool("safety", "widen_separation", s.widen_separation);
  r.Bool("safety", "drag_limited_heading", s.drag_limited_heading);
  r.Number("safety", "heading_margin_m", s.heading_margin, 0.0, 1e3);
  r.Number("safety", "wind_bound_mps", s.wind_bound, 0.0, 1e3);
  r.Bool("safety", "vertical", s.vertical.enabled);
  r.Number("safety", "vertical_threshold_m", s.vertical.threshold, 0.0, 1e4, true);
  r.Number("safety", "vertical_rate_margin_mps", s.vertical.rate_margin, 0.0, 100.0);
  r.Number("safety", "vertical_horizon_margin_s", s.vertical.horizon_margin, 0.0, 600.0);
  r.Number("safety", "pressure_uncertainty_m", s.vertical.pressure_uncertainty, 0.0, 1e4);
}

// The reaction time's source, once every key is known to be a known one (a misspelt key is the
// likelier cause of a missing one).
void WcertTables(Reader& r, const toml::table& root, const std::string& source, safety::SafetyParams& s) {
  std::string table;
  std::vector<std::string> widened, out_of_trim;
  r.String("safety", "wcert_table", table);
  r.Strings("safety", "widened_wcert_tables", widened);
  r.Strings("safety", "out_of_trim_wcert_tables", out_of_trim);
  const toml::table* t = root["safety"].as_table();
  const bool fixed = t && t->contains("wcert_s");
  if (table.empty() && !fixed) {
    r.Fail("safety.wcert_table", "is required (or wcert_s, a fixed reaction time): the reaction time must be the "
                                 "vehicle's");
  }
  if (!table.empty() && fixed) r.Fail("safety.wcert_s", "and safety.wcert_table are both given: give one");
  if (!widened.empty() && table.empty()) r.Fail("safety.widened_wcert_tables", "needs safety.wcert_table");
  if (!out_of_trim.empty() && table.empty()) r.Fail("safety.out_of_trim_wcert_tables", "needs safety.wcert_table");
  const auto relative = [&](const std::string& file) {
    const std::filesystem::path p(file);
    return p.is_relative() ? (std::filesystem::path(source).parent_path() / p).string() : file;
  };
  try {
    if (!table.empty()) {
      s.wcert_table = std::make_shared<const safety::WcertTable>(safety::WcertTable::Read(relative(table)));
    }
  } catch (const std::exception& e) {
    r.Fail("safety.wcert_table", std::string("cannot be used: ") + e.what());
  }
  try {
    for (std::string& file : widened) file = relative(file);
    s.widened_wcert_tables = safety::ReadWcertTables(widened);
  } catch (const std::exception& e) {
    r.Fail("safety.widened_wcert_tables", std::string("cannot be used: ") + e.what());
  }
  try {
    for (std::string& file : out_of_trim) file = relative(file);
    s.out_of_trim_tables = safety::ReadWcertTables(out_of_trim);
  } catch (const std::exception& e) {
    r.Fail("safety.out_of_trim_wcert_tables", std::string("cannot be used: ") + e.what());
  }
}

}  // namespace

live::ServiceParams DefaultServiceParams() {
  live::ServiceParams p;
  safety::SafetyParams& s = p.daa.safety;
  s.track.latency_mode = safety::LatencyMode::kAddToReactionTime;
  s.compensate_drag = true;
  s.vertical.enabled = true;
  s.checked_exit = true;
  s.widen_separation = true;
  s.drag_limited_heading = true;
  p.daa.gps_sigma = 5.0;
  return p;
}

live::ServiceParams ParseConfig(std::string_view text, const std::string& source) {
  const toml::table root = Reader::Parse(text, source);
  live::ServiceParams p = DefaultServiceParams();
  Reader r(root, source, "service configuration");

  EndpointKey(r, "inputs", "gdl90_listen", p.gdl90_listen, true);
  std::optional<live::Endpoint> endpoint = p.mavlink_listen;
  EndpointKey(r, "inputs", "mavlink_listen", endpoint, false);
  p.mavlink_listen = *endpoint;
  std::uint64_t integer = std::numeric_limits<std::uint64_t>::max();
  r.Integer("inputs", "own_address", integer, 0xFFFFFF);
  if (integer != std::numeric_limits<std::uint64_t>::max()) p.own_address = static_cast<std::uint32_t>(integer);

  endpoint = p.autopilot;
  EndpointKey(r, "outputs", "autopilot", endpoint, false);
  p.autopilot = *endpoint;
  integer = p.output.system_id;
  r.Integer("outputs", "system_id", integer, 255);
  p.output.system_id = static_cast<std::uint8_t>(integer);
  r.Number("outputs", "heartbeat_period_s", p.output.heartbeat_period, 0.0, 60.0, true);
  r.Number("outputs", "setpoint_period_s", p.output.setpoint_period, 0.0, 0.5, true);
  r.Number("outputs", "collision_period_s", p.output.collision_period, 0.0, 60.0, true);

  r.Number("service", "tick_period_s", p.tick_period, 0.0, 1.0, true);
  r.Number("service", "status_period_s", p.status_period, 0.0, 3600.0, true);
  integer = static_cast<std::uint64_t>(p.max_datagrams_per_wake);
  r.Integer("service", "max_datagrams_per_wake", integer, 1 << 16);
  if (integer == 0) r.Fail("service.max_datagrams_per_wake", "= 0 is out of range: must be in [1, 65536]");
  p.max_datagrams_per_wake = static_cast<int>(integer);
  r.Number("service", "track_check_period_s", p.daa.track_check_period, 0.0, 60.0, true);

  r.Number("ownship", "stale_after_s", p.ownship.stale_after, 0.0, 60.0, true);
  r.Number("ownship", "velocity_fresh_for_s", p.ownship.velocity_fresh_for, 0.0, 60.0, true);
  r.Number("ownship", "acceleration_window_s", p.ownship.acceleration_window, 0.0, 60.0, true);
  r.Number("ownship", "gps_sigma_m", p.daa.gps_sigma, 0.0, 1e3);
  p.ownship.reference = GeodeticKeys(r, "ownship", "reference_");

  r.Number("autopilot", "lost_after_s", p.link.lost_after, 0.0, 60.0, true);
  integer = std::numeric_limits<std::uint64_t>::max();
  r.Integer("autopilot", "system_id", integer, 255);
  if (integer != std::numeric_limits<std::uint64_t>::max()) p.link.system_id = static_cast<std::uint8_t>(integer);

  p.daa.waypoint = GeodeticKeys(r, "mission", "waypoint_");
  r.Number("mission", "cruise_speed_mps", p.daa.position.cruise_speed, 0.0, 200.0, true);

  SafetyKeys(r, p.daa.safety);
  r.Find("safety", "wcert_table");
  r.Find("safety", "widened_wcert_tables");
  r.Find("safety", "out_of_trim_wcert_tables");
  r.CheckUnknown();
  WcertTables(r, root, source, p.daa.safety);
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": " + e.what());
  }
  return p;
}

live::ServiceParams LoadConfig(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseConfig(text.str(), path.string());
}

}  // namespace heliguard::service
