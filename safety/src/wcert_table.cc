// WCERT tables: files and conservative lookup.
#include <heliguard/safety/wcert_table.h>

#include <heliguard/common/hash.h>
#include <heliguard/common/parallel.h>

#include <heliguard/reach/avoid_set.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>
#include <thread>

namespace heliguard::safety {
namespace {

int Count(double lo, double hi, double step, const char* field, bool zero_allowed = false) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && std::isfinite(step) && step > 0.0 && hi >= lo &&
        (lo > 0.0 || (zero_allowed && lo == 0.0)))) {
    throw std::invalid_argument(std::string("WcertGrid.") + field + ": the range must be finite, " +
                                (zero_allowed ? "non-negative" : "positive") + " and ordered, the step > 0");
  }
  const double n = (hi - lo) / step;
  if (!(n <= 1e5)) throw std::invalid_argument(std::string("WcertGrid.") + field + ": more than 1e5 nodes");
  if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n)) {
    throw std::invalid_argument(std::string("WcertGrid.") + field + "_step must divide the range");
  }
  return static_cast<int>(std::lround(n)) + 1;
}

// The CSV's checksum: FNV-1a from this basis, FNV's own (14695981039346656037) with its last
// digit lost. Every table written so far carries it, so it stays.
constexpr std::uint64_t kChecksumBasis = 1469598103934665603ull;

std::string CsvText(const WcertTable& t) {
  std::ostringstream out;
  out.precision(17);
  out << "a_max_mps2,v_mps,airspeed_mps,wcert_s,wcmmd_m\n";
  for (int i = 0; i < t.grid.a_count(); ++i) {
    for (int j = 0; j < t.grid.v_count(); ++j) {
      for (int k = 0; k < t.grid.s_count(); ++k) {
        out << t.grid.a(i) << ',' << t.grid.v(j) << ',' << t.grid.s(k) << ',' << t.At(i, j, k) << ','
            << t.Wcmmd(i, j, k) << '\n';
      }
    }
  }
  return out.str();
}

}  // namespace

int WcertGrid::a_count() const { return Count(a_min, a_max, a_step, "a"); }
int WcertGrid::v_count() const { return Count(v_min, v_max, v_step, "v"); }
int WcertGrid::s_count() const { return Count(s_min, s_max, s_step, "s", true); }

void WcertGrid::Validate() const {
  const double nodes = static_cast<double>(a_count()) * v_count() * s_count();
  if (nodes > 1e7) throw std::invalid_argument("WcertGrid: more than 1e7 nodes");
}

const char* ConfigurationName(WcertConfiguration c) {
  switch (c) {
    case WcertConfiguration::kKinematic: return "kinematic";
    case WcertConfiguration::kRotationalInertia: return "ri";
    case WcertConfiguration::kRotationalInertiaDrag: return "ri_drag";
    case WcertConfiguration::kRotationalInertiaDragDelay: return "ri_drag_delay";
  }
  return "?";
}

WcertConfiguration ParseConfiguration(const std::string& name) {
  for (WcertConfiguration c : {WcertConfiguration::kKinematic, WcertConfiguration::kRotationalInertia,
                               WcertConfiguration::kRotationalInertiaDrag,
                               WcertConfiguration::kRotationalInertiaDragDelay}) {
    if (name == ConfigurationName(c)) return c;
  }
  throw std::invalid_argument("configuration '" + name + "' is not one of kinematic, ri, ri_drag, ri_drag_delay");
}

double WcertTable::Wcmmd(int i, int j, int k) const {
  const double v = grid.v(j);
  return reach::AvoidSet(grid.a(i), r_min).Wcmmd(v) + v * (At(i, j, k) + delay);
}

std::string WcertTable::Case() const {
  if (grid.s_max == 0.0 && directions == 1 && boundary_points == 1 && !compensate_drag) {
    return "head-on, quadrotor at rest, boundary apex";
  }
  std::ostringstream text;
  text << "worst of " << directions << " air-velocity heading(s) and " << boundary_points
       << " boundary point(s) per node, from level flight in trim";
  if (start_acceleration > 0.0) {
    text << " and from starts accelerating at " << start_acceleration
         << " m/s^2 against, across and along the air velocity";
  }
  text << ", "
       << (compensate_drag ? "drag-compensating maneuver" : "the paper's maneuver");
  return text.str();
}

double WcertTable::Lookup(double a, double v, double airspeed) const {
  auto index = [](double x, double lo, double step, int count, const char* what) {
    const double f = (x - lo) / step;
    if (!(std::isfinite(x) && f >= -1e-9 && f <= count - 1 + 1e-9)) {
      std::ostringstream msg;
      msg << "WcertTable::Lookup: " << what << " = " << x << " is outside the table's grid [" << lo << ", "
          << lo + (count - 1) * step << "]";
      throw std::out_of_range(msg.str());
    }
    return std::clamp(f, 0.0, static_cast<double>(count - 1));
  };
  const double fi = index(a, grid.a_min, grid.a_step, grid.a_count(), "a_max");
  const double fj = index(v, grid.v_min, grid.v_step, grid.v_count(), "v");
  const double fk = index(airspeed, grid.s_min, grid.s_step, grid.s_count(), "airspeed");
  auto bracket = [](double f, int count) {
    const int lo = static_cast<int>(std::floor(f + 1e-9));
    return std::pair<int, int>{lo, std::min(lo + (f - lo > 1e-9 ? 1 : 0), count - 1)};
  };
  const auto [i0, i1] = bracket(fi, grid.a_count());
  const auto [j0, j1] = bracket(fj, grid.v_count());
  const int k1 = bracket(fk, grid.s_count()).second;
  // The air speed is a bound, not a value: every node up to it (the WCERT is not monotone in
  // it, and the air speed changes in flight).
  double worst = 0.0;
  for (int i : {i0, i1}) {
    for (int j : {j0, j1}) {
      for (int k = 0; k <= k1; ++k) worst = std::max(worst, At(i, j, k));
    }
  }
  return worst;
}

WcertBound WcertTable::Bound(double a, double v, double airspeed) const {
  if (!std::isfinite(v) || !std::isfinite(airspeed)) return {max_wcert, true};
  const double v_top = grid.v(grid.v_count() - 1), s_top = grid.s(grid.s_count() - 1);
  const double vc = std::clamp(v, grid.v_min, v_top), sc = std::clamp(airspeed, grid.s_min, s_top);
  double wcert = Lookup(a, vc, sc);
  const bool outside = vc != v || sc != airspeed;
  // The outward rise of the last step at the edge crossed, per step beyond it.
  auto extend = [&](double beyond, double step, double inward) {
    const double rise = std::max(wcert - inward, 0.0);
    return rise * beyond / step;
  };
  double extra = 0.0;
  if (v != vc && grid.v_count() > 1) {
    const double in = v > vc ? vc - grid.v_step : vc + grid.v_step;
    extra += extend(std::abs(v - vc), grid.v_step, Lookup(a, in, sc));
  }
  if (airspeed > sc && grid.s_count() > 1) {
    extra += extend(airspeed - sc, grid.s_step, Lookup(a, vc, sc - grid.s_step));
  }
  wcert += extra;
  // And one search step: the most a column of the shipped table rises along v beyond 35 m/s.
  if (outside) wcert += dt;
  return {wcert, outside};
}

void WcertTable::Write(const std::filesystem::path& csv, const std::filesystem::path& json,
                       const std::string& csv_name) const {
  grid.Validate();
  if (wcert.size() != static_cast<std::size_t>(grid.a_count() * grid.v_count() * grid.s_count())) {
    throw WcertTableError("WcertTable::Write: " + std::to_string(wcert.size()) + " values for a grid of " +
                          std::to_string(grid.a_count() * grid.v_count() * grid.s_count()) + " nodes");
  }
  const std::string text = CsvText(*this);
  {
    std::ofstream out(csv);
    out << text;
    if (!out) throw WcertTableError("cannot write " + csv.string());
  }
  nlohmann::json meta;
  meta["format"] = "heliguard wcert table";
  meta["version"] = 2;
  meta["configuration"] = ConfigurationName(configuration);
  meta["grid"] = {{"a_min_mps2", grid.a_min}, {"a_max_mps2", grid.a_max}, {"a_step_mps2", grid.a_step},
                  {"v_min_mps", grid.v_min},  {"v_max_mps", grid.v_max},  {"v_step_mps", grid.v_step},
                  {"airspeed_min_mps", grid.s_min}, {"airspeed_max_mps", grid.s_max},
                  {"airspeed_step_mps", grid.s_step}};
  meta["directions"] = directions;
  meta["boundary_points"] = boundary_points;
  meta["compensate_drag"] = compensate_drag;
  meta["max_wcert_s"] = max_wcert;
  meta["start_acceleration_mps2"] = start_acceleration;
  meta["dt_s"] = dt;
  meta["delay_s"] = delay;
  meta["r_min_m"] = r_min;
  meta["case"] = Case();
  meta["csv"] = csv_name.empty() ? csv.filename().string() : csv_name;
  meta["rows"] = static_cast<int>(wcert.size());
  meta["fnv1a64"] = std::to_string(common::Fnv1a64(text, kChecksumBasis));
  std::ofstream out(json);
  out << meta.dump(2) << '\n';
  if (!out) throw WcertTableError("cannot write " + json.string());
}

std::vector<std::string> WcertTableFiles(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw WcertTableError(dir.string() + ": not a directory of WCERT tables");
  }
  std::vector<std::string> files;
  for (const auto& sub : std::filesystem::directory_iterator(dir)) {
    if (!sub.is_directory()) continue;
    for (const auto& f : std::filesystem::directory_iterator(sub.path())) {
      if (f.is_regular_file() && f.path().extension() == ".json") files.push_back(f.path().string());
    }
  }
  if (files.empty()) throw WcertTableError(dir.string() + ": holds no WCERT table (DIR/*/*.json)");
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::shared_ptr<const WcertTable>> ReadWcertTables(const std::vector<std::string>& files) {
  std::vector<std::shared_ptr<const WcertTable>> tables;
  for (const std::string& f : files) tables.push_back(std::make_shared<const WcertTable>(WcertTable::Read(f)));
  return tables;
}

WcertTable WcertTable::Read(const std::filesystem::path& json_path) {
  const std::string who = json_path.string();
  std::ifstream in(json_path);
  if (!in) throw WcertTableError(who + ": cannot be read");
  nlohmann::json meta;
  try {
    meta = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw WcertTableError(who + ": not valid JSON (" + e.what() + ")");
  }
  WcertTable t;
  try {
    if (meta.at("format").get<std::string>() != "heliguard wcert table" || !meta.at("version").is_number_integer() ||
        meta.at("version").get<int>() != 2) {
      throw WcertTableError(who + ": not a heliguard wcert table of version 2 (version 1 tables: compute them again)");
    }
    t.configuration = ParseConfiguration(meta.at("configuration").get<std::string>());
    const auto& g = meta.at("grid");
    t.grid = {g.at("a_min_mps2").get<double>(), g.at("a_max_mps2").get<double>(), g.at("a_step_mps2").get<double>(),
              g.at("v_min_mps").get<double>(),  g.at("v_max_mps").get<double>(),  g.at("v_step_mps").get<double>(),
              g.at("airspeed_min_mps").get<double>(), g.at("airspeed_max_mps").get<double>(),
              g.at("airspeed_step_mps").get<double>()};
    t.grid.Validate();
    if (!meta.at("directions").is_number_integer() || !meta.at("boundary_points").is_number_integer() ||
        !meta.at("compensate_drag").is_boolean()) {
      throw WcertTableError(who + ": directions and boundary_points must be integers, compensate_drag a boolean");
    }
    t.directions = meta.at("directions").get<int>();
    t.boundary_points = meta.at("boundary_points").get<int>();
    t.compensate_drag = meta.at("compensate_drag").get<bool>();
    t.max_wcert = meta.at("max_wcert_s").get<double>();
    if (t.directions < 1 || t.boundary_points < 1 || (t.grid.s_max > 0.0 && t.directions < 2) ||
        !(t.max_wcert > 0.0 && t.max_wcert <= 60.0)) {
      throw WcertTableError(who + ": directions and boundary_points must be >= 1 (directions >= 2 with air speeds "
                                  "above 0), max_wcert_s in (0, 60]");
    }
    // Absent in the tables computed before starts out of trim were searched: those are in trim.
    t.start_acceleration = meta.value("start_acceleration_mps2", 0.0);
    if (!(std::isfinite(t.start_acceleration) && t.start_acceleration >= 0.0 && t.start_acceleration <= 30.0)) {
      throw WcertTableError(who + ": start_acceleration_mps2 must be in [0, 30]");
    }
    t.dt = meta.at("dt_s").get<double>();
    t.delay = meta.at("delay_s").get<double>();
    t.r_min = meta.at("r_min_m").get<double>();
    if (!(std::isfinite(t.dt) && t.dt > 0.0) || !(std::isfinite(t.r_min) && t.r_min > 0.0) ||
        !(std::isfinite(t.delay) && t.delay >= 0.0) ||
        (t.delay != 0.0 && t.configuration != WcertConfiguration::kRotationalInertiaDragDelay)) {
      throw WcertTableError(who + ": dt_s and r_min_m must be > 0, delay_s >= 0 (and 0 unless ri_drag_delay)");
    }
    if (!meta.at("rows").is_number_integer()) throw WcertTableError(who + ": rows must be an integer");
    const std::filesystem::path csv = json_path.parent_path() / meta.at("csv").get<std::string>();
    std::ifstream c(csv);
    if (!c) throw WcertTableError(who + ": its CSV " + csv.string() + " cannot be read");
    std::ostringstream text;
    text << c.rdbuf();
    if (std::to_string(common::Fnv1a64(text.str(), kChecksumBasis)) != meta.at("fnv1a64").get<std::string>()) {
      throw WcertTableError(who + ": " + csv.string() + " does not match its checksum (truncated or edited)");
    }
    std::istringstream lines(text.str());
    std::string line;
    std::getline(lines, line);
    const int nv = t.grid.v_count(), ns = t.grid.s_count();
    const int rows = t.grid.a_count() * nv * ns;
    if (meta.at("rows").get<int>() != rows) throw WcertTableError(who + ": row count does not match the grid");
    for (int i = 0; i < t.grid.a_count(); ++i) {
      for (int j = 0; j < nv; ++j) {
        for (int k = 0; k < ns; ++k) {
          const std::string number = std::to_string((i * nv + j) * ns + k + 1);
          if (!std::getline(lines, line)) throw WcertTableError(who + ": the CSV ends before row " + number);
          double a, v, s, w, m;
          char sep[4] = {0, 0, 0, 0};
          std::istringstream row(line);
          std::string rest;
          const bool parsed = static_cast<bool>(row >> a >> sep[0] >> v >> sep[1] >> s >> sep[2] >> w >> sep[3] >> m) &&
                              sep[0] == ',' && sep[1] == ',' && sep[2] == ',' && sep[3] == ',' && !(row >> rest);
          if (!parsed || std::abs(a - t.grid.a(i)) > 1e-9 || std::abs(v - t.grid.v(j)) > 1e-9 ||
              std::abs(s - t.grid.s(k)) > 1e-9 || !std::isfinite(w) || w < 0.0) {
            throw WcertTableError(who + ": CSV row " + number + " ('" + line +
                                  "') is not the expected grid node or has an invalid WCERT");
          }
          t.wcert.push_back(w);
        }
      }
    }
    while (std::getline(lines, line)) {
      if (!line.empty()) throw WcertTableError(who + ": the CSV has rows beyond the grid");
    }
  } catch (const nlohmann::json::exception& e) {
    throw WcertTableError(who + ": missing or mistyped field (" + e.what() + ")");
  } catch (const std::invalid_argument& e) {
    throw WcertTableError(who + ": " + e.what());
  }
  return t;
}

}  // namespace heliguard::safety
