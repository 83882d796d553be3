// TOML scenario files, checked key by key. The only translation unit that includes toml++.
#include <heliguard/sim/scenario_file.h>

#include <heliguard/common/toml_reader.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <fstream>
#include <set>
#include <sstream>

namespace heliguard::sim {
namespace {

using Reader = common::TomlReader<ScenarioError>;

}  // namespace

Scenario ParseScenario(std::string_view text, const std::string& source, const Scenario& base) {
  const toml::table root = Reader::Parse(text, source);
  Scenario s = base;
  Reader r(root, source, "scenario", {"intruder"});
  r.String("", "name", s.name);
  r.Number("", "duration_s", s.duration, 0.0, 1e6, true);
  r.Vector("mission", "start_ned_m", s.start_ned);
  r.Vector("mission", "waypoint_ned_m", s.waypoint_ned);
  r.Number("mission", "cruise_speed_mps", s.hybrid.control.position.cruise_speed, 0.0, 200.0, true);
  r.Vector("air", "wind_ned_mps", s.wind_ned);
  r.Number("sensors", "gps_sigma_m", s.hybrid.gps_sigma, 0.0, 1e3);
  r.Number("sensors", "gps_rate_hz", s.hybrid.gps_rate, 0.0, 1e3, true);
  r.Number("sensors", "gps_correlation_time_s", s.hybrid.gps_correlation_time, 0.0, 1e5);
  r.Integer("sensors", "seed", s.hybrid.seed, 1ull << 62);
  r.Number("adsb", "rate_hz", s.link.report_rate, 0.0, 100.0, true);
  r.Number("adsb", "latency_s", s.link.latency, 0.0, 60.0);
  r.Number("adsb", "drop_probability", s.link.drop_probability, 0.0, 1.0);
  r.Number("adsb", "position_sigma_m", s.link.position_sigma, 0.0, 1e3);
  r.Integer("adsb", "seed", s.link.seed, 1ull << 62);
  std::string mode = s.hybrid.safety.track.latency_mode == safety::LatencyMode::kAddToReactionTime ? "add" : "propagate";
  r.String("adsb", "latency_mode", mode);
  if (mode == "propagate") {
    s.hybrid.safety.track.latency_mode = safety::LatencyMode::kPropagateByAge;
  } else if (mode == "add") {
    s.hybrid.safety.track.latency_mode = safety::LatencyMode::kAddToReactionTime;
  } else {
    r.Fail("adsb.latency_mode", "= \"" + mode + "\" is out of range: must be \"propagate\" or \"add\"");
  }
  r.Number("safety", "max_acceleration_mps2", s.hybrid.safety.max_acceleration, 0.0, 100.0, true);
  r.Number("safety", "min_separation_m", s.hybrid.safety.min_separation, 0.0, 1e4, true);
  r.Number("safety", "wcert_s", s.hybrid.safety.reaction_time, 0.0, 60.0);
  r.Number("safety", "max_latency_s", s.hybrid.safety.max_latency, 0.0, 60.0);
  if (s.hybrid.safety.track.latency_mode == safety::LatencyMode::kAddToReactionTime &&
      s.link.latency > s.hybrid.safety.max_latency) {
    std::ostringstream msg;
    msg << "= " << s.link.latency << " s is above safety.max_latency_s = " << s.hybrid.safety.max_latency
        << " s: with adsb.latency_mode = \"add\" only max_latency_s is added to the reaction time, so it must "
           "cover the link's latency";
    r.Fail("adsb.latency_s", msg.str());
  }
  r.Number("safety", "inflation_m", s.hybrid.safety.inflation, 0.0, 1e3);
  r.Number("safety", "stale_after_s", s.hybrid.safety.track.stale_after, 0.0, 3600.0, true);
  r.Number("safety", "innovation_gate", s.hybrid.safety.track.innovation_gate, 0.0, 1e9, true);
  r.Bool("safety", "compensate_drag", s.hybrid.safety.compensate_drag);
  r.Bool("safety", "checked_exit", s.hybrid.safety.checked_exit);
  r.Bool("safety", "widen_separation", s.hybrid.safety.widen_separation);
  r.Bool("safety", "drag_limited_heading", s.hybrid.safety.drag_limited_heading);
  r.Number("safety", "heading_margin_m", s.hybrid.safety.heading_margin, 0.0, 1e3);
  r.Number("safety", "return_margin_m", s.hybrid.safety.return_margin, 0.0, 1e3);
  r.Number("safety", "risk_budget", s.hybrid.safety.risk_budget, 0.0, 1.0);
  if (!(s.hybrid.safety.risk_budget < 1.0)) r.Fail("safety.risk_budget", "= 1 is out of range: must be in [0, 1)");
  r.Number("safety", "own_position_sigma_m", s.hybrid.safety.own_position_sigma, 0.0, 1e3);
  double wind_bound = std::numeric_limits<double>::quiet_NaN();
  r.Number("safety", "wind_bound_mps", wind_bound, 0.0, 1e3);
  r.Bool("safety", "envelope_protection", s.hybrid.safety.envelope_protection);
  r.Number("safety", "envelope_margin_mps", s.hybrid.safety.envelope_margin, 0.0, 100.0);
  safety::VerticalParams& vertical = s.hybrid.safety.vertical;
  r.Bool("safety", "vertical", vertical.enabled);
  r.Number("safety", "vertical_threshold_m", vertical.threshold, 0.0, 1e4, true);
  r.Number("safety", "vertical_rate_margin_mps", vertical.rate_margin, 0.0, 100.0);
  r.Number("safety", "vertical_horizon_margin_s", vertical.horizon_margin, 0.0, 600.0);
  r.Number("safety", "pressure_uncertainty_m", vertical.pressure_uncertainty, 0.0, 1e4);
  if (std::isfinite(wind_bound)) s.wind_bound = wind_bound;
  // A fixed reaction time without a table of the file's own: the base's table is not flown.
  const toml::table* safety_table = root["safety"].as_table();
  if (safety_table && safety_table->contains("wcert_s") && !safety_table->contains("wcert_table")) s.wcert_table.clear();
  // Another table of the file's own: the base's widened tables are for the base's table.
  if (safety_table && (safety_table->contains("wcert_s") || safety_table->contains("wcert_table"))) {
    s.widened_wcert_tables.clear();
    s.out_of_trim_tables.clear();
  }
  r.String("safety", "wcert_table", s.wcert_table);
  r.Strings("safety", "widened_wcert_tables", s.widened_wcert_tables);
  r.Strings("safety", "out_of_trim_wcert_tables", s.out_of_trim_tables);
  // Relative to the scenario file.
  const auto relative_to_file = [&](std::string& file) {
    if (!file.empty() && std::filesystem::path(file).is_relative()) {
      file = (std::filesystem::path(source).parent_path() / file).string();
    }
  };
  relative_to_file(s.wcert_table);
  if (safety_table && safety_table->contains("widened_wcert_tables")) {
    for (std::string& file : s.widened_wcert_tables) relative_to_file(file);
  }
  if (safety_table && safety_table->contains("out_of_trim_wcert_tables")) {
    for (std::string& file : s.out_of_trim_tables) relative_to_file(file);
  }
  r.String("traffic", "file", s.traffic.file);
  if (!s.traffic.file.empty() && std::filesystem::path(s.traffic.file).is_relative()) {
    s.traffic.file = (std::filesystem::path(source).parent_path() / s.traffic.file).lexically_normal().string();
  }
  r.String("traffic", "format", s.traffic.format);
  if (!s.traffic.format.empty() && s.traffic.format != "gdl90" && s.traffic.format != "mavlink" &&
      s.traffic.format != "opensky") {
    r.Fail("traffic.format", "= \"" + s.traffic.format + "\" is out of range: must be \"gdl90\", \"mavlink\" or \"opensky\"");
  }
  {
    constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();
    Eigen::Vector3d ref(kUnset, kUnset, kUnset);
    r.Number("traffic", "reference_latitude_deg", ref.x(), -90.0, 90.0);
    r.Number("traffic", "reference_longitude_deg", ref.y(), -180.0, 180.0);
    r.Number("traffic", "reference_height_m", ref.z(), -1e4, 1e5);
    const int given = std::isfinite(ref.x()) + std::isfinite(ref.y()) + std::isfinite(ref.z());
    if (given == 3) {
      s.traffic.reference = ref;
    } else if (given != 0) {
      r.Fail("traffic.reference_*", "must be given all three (latitude, longitude, height) or none");
    }
    double start = kUnset;
    r.Number("traffic", "start_time_s", start, 0.0, 1e11);
    if (std::isfinite(start)) s.traffic.start_time = start;
    r.Number("traffic", "max_gap_s", s.traffic.max_gap, 0.0, 3600.0, true);
  }
  if (const toml::node* list = root.get("intruder")) {
    const toml::array* a = list->as_array();
    if (!a) r.Fail("intruder", "must be an array of tables ([[intruder]])");
    s.intruders.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const std::string path = "intruder[" + std::to_string(i) + "]";
      const toml::table* t = (*a)[i].as_table();
      if (!t) r.Fail(path, "must be a table");
      IntruderSpec spec;
      spec.callsign.clear();
      for (const char* required : {"address", "position_ned_m", "velocity_ned_mps"}) {
        if (!t->contains(required)) r.Fail(path + "." + required, "is required");
      }
      for (const auto& [key, node] : *t) {
        const std::string k(key.str());
        if (k == "callsign") {
          const auto v = node.value<std::string>();
          if (!v || v->size() > 8) r.Fail(path + ".callsign", "must be a string of at most 8 characters");
          spec.callsign = *v;
        } else if (k == "address") {
          const auto v = node.value_exact<std::int64_t>();
          if (!v || *v < 0 || *v > 0xFFFFFF) r.Fail(path + ".address", "must be a 24-bit ICAO address");
          spec.address = static_cast<std::uint32_t>(*v);
        } else if (k == "position_ned_m") {
          r.Vector(&node, path + "." + k, spec.position_ned);
        } else if (k == "velocity_ned_mps") {
          r.Vector(&node, path + "." + k, spec.velocity_ned);
        } else if (k == "pressure_altitude") {
          const auto v = node.value_exact<bool>();
          if (!v) r.Fail(path + ".pressure_altitude", "must be true or false");
          spec.pressure_altitude = *v;
        } else if (k == "emitter_category") {
          const auto v = node.value_exact<std::int64_t>();
          if (!v || *v < 0 || *v > 39) r.Fail(path + ".emitter_category", "must be an ADS-B emitter category, 0 to 39");
          spec.emitter_category = static_cast<std::uint8_t>(*v);
        } else {
          r.Fail(path + "." + k, "is not a known intruder key");
        }
      }
      // Without a callsign the aircraft is named by its address, as traffic displays do.
      if (spec.callsign.empty()) {
        char hex[8];
        std::snprintf(hex, sizeof hex, "%06X", static_cast<unsigned>(spec.address));
        spec.callsign = hex;
      }
      s.intruders.push_back(spec);
    }
  }
  r.CheckUnknown();
  try {
    s.Validate();
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(source + ": " + e.what());
  }
  return s;
}

Scenario LoadScenario(const std::filesystem::path& path, const Scenario& base) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path.string() + ": cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  return ParseScenario(text.str(), path.string(), base);
}

}  // namespace heliguard::sim
