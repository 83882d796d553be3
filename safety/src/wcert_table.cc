// WCERT tables: parallel computation, files, conservative lookup.
#include <heliguard/safety/wcert_table.h>

#include <heliguard/reach/avoid_set.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

namespace heliguard::safety {
namespace {

int Count(double lo, double hi, double step, const char* field) {
  if (!(std::isfinite(lo) && std::isfinite(hi) && std::isfinite(step) && step > 0.0 && hi >= lo && lo > 0.0)) {
    throw std::invalid_argument(std::string("WcertGrid.") + field +
                                ": the range must be finite, positive and ordered, the step > 0");
  }
  const double n = (hi - lo) / step;
  if (!(n <= 1e5)) throw std::invalid_argument(std::string("WcertGrid.") + field + ": more than 1e5 nodes");
  if (std::abs(n - std::round(n)) > 1e-9 * std::max(1.0, n)) {
    throw std::invalid_argument(std::string("WcertGrid.") + field + "_step must divide the range");
  }
  return static_cast<int>(std::lround(n)) + 1;
}

std::uint64_t Fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::string CsvText(const WcertTable& t) {
  std::ostringstream out;
  out.precision(17);
  out << "a_max_mps2,v_mps,wcert_s,wcmmd_m\n";
  for (int i = 0; i < t.grid.a_count(); ++i) {
    for (int j = 0; j < t.grid.v_count(); ++j) {
      out << t.grid.a(i) << ',' << t.grid.v(j) << ',' << t.At(i, j) << ',' << t.Wcmmd(i, j) << '\n';
    }
  }
  return out.str();
}

}  // namespace

int WcertGrid::a_count() const { return Count(a_min, a_max, a_step, "a"); }
int WcertGrid::v_count() const { return Count(v_min, v_max, v_step, "v"); }
void WcertGrid::Validate() const {
  (void)a_count();
  (void)v_count();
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

double WcertTable::Wcmmd(int i, int j) const {
  const double a = grid.a(i), v = grid.v(j);
  return v * std::sqrt(2.0 * r_min / a) + v * (At(i, j) + delay);
}

double WcertTable::Lookup(double a, double v) const {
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
  const int i0 = static_cast<int>(std::floor(fi + 1e-9)), j0 = static_cast<int>(std::floor(fj + 1e-9));
  const int i1 = std::min(i0 + (fi - i0 > 1e-9 ? 1 : 0), grid.a_count() - 1);
  const int j1 = std::min(j0 + (fj - j0 > 1e-9 ? 1 : 0), grid.v_count() - 1);
  return std::max({At(i0, j0), At(i0, j1), At(i1, j0), At(i1, j1)});
}

void WcertTable::Write(const std::filesystem::path& csv, const std::filesystem::path& json,
                       const std::string& csv_name) const {
  const std::string text = CsvText(*this);
  {
    std::ofstream out(csv);
    out << text;
    if (!out) throw WcertTableError("cannot write " + csv.string());
  }
  nlohmann::json meta;
  meta["format"] = "heliguard wcert table";
  meta["version"] = 1;
  meta["configuration"] = ConfigurationName(configuration);
  meta["grid"] = {{"a_min_mps2", grid.a_min}, {"a_max_mps2", grid.a_max}, {"a_step_mps2", grid.a_step},
                  {"v_min_mps", grid.v_min},  {"v_max_mps", grid.v_max},  {"v_step_mps", grid.v_step}};
  meta["dt_s"] = dt;
  meta["delay_s"] = delay;
  meta["r_min_m"] = r_min;
  meta["case"] = "head-on, quadrotor at rest, boundary apex";
  meta["csv"] = csv_name.empty() ? csv.filename().string() : csv_name;
  meta["rows"] = static_cast<int>(wcert.size());
  meta["fnv1a64"] = std::to_string(Fnv1a(text));
  std::ofstream out(json);
  out << meta.dump(2) << '\n';
  if (!out) throw WcertTableError("cannot write " + json.string());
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
        meta.at("version").get<int>() != 1) {
      throw WcertTableError(who + ": not a heliguard wcert table of version 1");
    }
    t.configuration = ParseConfiguration(meta.at("configuration").get<std::string>());
    const auto& g = meta.at("grid");
    t.grid = {g.at("a_min_mps2").get<double>(), g.at("a_max_mps2").get<double>(), g.at("a_step_mps2").get<double>(),
              g.at("v_min_mps").get<double>(),  g.at("v_max_mps").get<double>(),  g.at("v_step_mps").get<double>()};
    t.grid.Validate();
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
    if (std::to_string(Fnv1a(text.str())) != meta.at("fnv1a64").get<std::string>()) {
      throw WcertTableError(who + ": " + csv.string() + " does not match its checksum (truncated or edited)");
    }
    std::istringstream lines(text.str());
    std::string line;
    std::getline(lines, line);
    const int rows = t.grid.a_count() * t.grid.v_count();
    if (meta.at("rows").get<int>() != rows) throw WcertTableError(who + ": row count does not match the grid");
    for (int i = 0; i < t.grid.a_count(); ++i) {
      for (int j = 0; j < t.grid.v_count(); ++j) {
        if (!std::getline(lines, line)) throw WcertTableError(who + ": the CSV ends before row " + std::to_string(i * t.grid.v_count() + j + 1));
        double a, v, w, m;
        char sep1 = 0, sep2 = 0, sep3 = 0;
        std::istringstream row(line);
        std::string rest;
        const bool parsed = static_cast<bool>(row >> a >> sep1 >> v >> sep2 >> w >> sep3 >> m) &&
                            sep1 == ',' && sep2 == ',' && sep3 == ',' && !(row >> rest);
        if (!parsed || std::abs(a - t.grid.a(i)) > 1e-9 ||
            std::abs(v - t.grid.v(j)) > 1e-9 || !std::isfinite(w) || w < 0.0) {
          throw WcertTableError(who + ": CSV row " + std::to_string(i * t.grid.v_count() + j + 1) + " ('" + line +
                                "') is not the expected grid node or has an invalid WCERT");
        }
        t.wcert.push_back(w);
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

WcertTable ComputeWcertTable(WcertConfiguration configuration, const WcertGrid& grid, double dt, double delay,
                             int threads, const std::function<void(int, int)>& progress, WcertMethod method) {
  grid.Validate();
  if (!(dt > 0.0) || !(delay >= 0.0) || threads < 1) {
    throw std::invalid_argument("ComputeWcertTable: dt must be > 0, delay >= 0 and threads >= 1");
  }
  WcertTable t;
  t.configuration = configuration;
  t.grid = grid;
  t.dt = dt;
  t.delay = configuration == WcertConfiguration::kRotationalInertiaDragDelay ? delay : 0.0;
  const int na = grid.a_count(), nv = grid.v_count(), total = na * nv;
  t.wcert.assign(static_cast<std::size_t>(total), 0.0);
  const WcertConfiguration simulated =
      configuration == WcertConfiguration::kRotationalInertiaDragDelay ? WcertConfiguration::kRotationalInertiaDrag
                                                                       : configuration;
  const WcertSearch search(simulated, {}, {}, t.r_min);
  std::atomic<int> next{0}, done{0};
  std::atomic<bool> failed{false};
  std::exception_ptr failure;  // written under `mutex`, read after the join
  std::mutex mutex;
  auto work = [&] {
    for (int cell; (cell = next.fetch_add(1)) < total;) {
      try {
        const double a = grid.a(cell / nv), v = grid.v(cell % nv);
        const double th_c = reach::AvoidSet(a, t.r_min).CriticalAngle(v);
        t.wcert[static_cast<std::size_t>(cell)] =
            method == WcertMethod::kFast ? search.FastSearch(a, v, th_c, dt) : search.LinearSearch(a, v, th_c, dt);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        failed.store(true);
        next.store(total);  // stop handing out cells
      }
      done.fetch_add(1);
    }
  };
  std::vector<std::thread> pool;
  // Whatever happens on this thread (a throwing progress callback, a thread that cannot start),
  // the workers are stopped and joined before it propagates.
  auto stop_and_join = [&] {
    next.store(total);
    for (std::thread& th : pool) {
      if (th.joinable()) th.join();
    }
  };
  try {
    for (int k = 0; k < threads; ++k) pool.emplace_back(work);
    while (done.load() < total) {
      if (failed.load()) break;
      if (progress) progress(done.load(), total);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  } catch (...) {
    stop_and_join();
    throw;
  }
  stop_and_join();
  if (failure) std::rethrow_exception(failure);
  if (progress) progress(total, total);
  return t;
}

}  // namespace heliguard::safety
