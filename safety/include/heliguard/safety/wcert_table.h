// WCERT tables over (a_max, v): computed in parallel, written as CSV plus JSON metadata, read
// back with every field checked, and looked up conservatively.
#pragma once

#include <heliguard/safety/wcert.h>

#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace heliguard::safety {

/// The table's grid. Defaults: a_max 5..15 m/s^2 step 0.5, v 50..100 m/s step 2.5 (the paper's).
struct WcertGrid {
  double a_min = 5.0, a_max = 15.0, a_step = 0.5;    ///< m/s^2
  double v_min = 50.0, v_max = 100.0, v_step = 2.5;  ///< m/s
  int a_count() const;
  int v_count() const;
  double a(int i) const { return a_min + i * a_step; }
  double v(int j) const { return v_min + j * v_step; }
  /// Throws std::invalid_argument naming the field (steps must divide the ranges).
  void Validate() const;
};

/// A table file that cannot be used: names the file and the reason.
class WcertTableError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

const char* ConfigurationName(WcertConfiguration c);
/// Parses "kinematic", "ri", "ri_drag", "ri_drag_delay"; throws std::invalid_argument.
WcertConfiguration ParseConfiguration(const std::string& name);

/// WCERT (s) on every grid node for one configuration, head-on, quadrotor at rest.
class WcertTable {
 public:
  WcertConfiguration configuration = WcertConfiguration::kRotationalInertiaDrag;
  WcertGrid grid;
  double dt = 0.05;      ///< search step, s
  double delay = 0.0;    ///< ADS-B delay added to the WCMMD (kRotationalInertiaDragDelay), s
  double r_min = 20.0;   ///< m
  std::vector<double> wcert;  ///< a-major: wcert[i * v_count + j], s

  double At(int i, int j) const { return wcert[static_cast<std::size_t>(i * grid.v_count() + j)]; }
  /// Recomputed worst-case minimum maneuver distance v sqrt(2 r / a) + v (WCERT + delay), m.
  double Wcmmd(int i, int j) const;
  /// Conservative lookup: the largest of the grid values around (a, v) (never below any of
  /// them). Outside the grid: std::out_of_range naming the value and the grid's range.
  double Lookup(double a, double v) const;

  /// Writes the CSV (a_max_mps2, v_mps, wcert_s, wcmmd_m) and the JSON metadata (with the CSV's
  /// row count and FNV-1a checksum). The JSON names the CSV `csv_name` (default: the CSV path's
  /// file name), to be found beside it.
  void Write(const std::filesystem::path& csv, const std::filesystem::path& json,
             const std::string& csv_name = "") const;
  /// Reads a table from its JSON metadata file (the CSV named in it, beside it); rejects a
  /// missing field, a grid mismatch, a missing/extra/reordered row, a non-finite or negative
  /// value, or a CSV whose checksum differs (truncated or edited) with WcertTableError.
  static WcertTable Read(const std::filesystem::path& json);
};

/// How each cell is searched: one simulation per cell (the default), or Algorithm 1 literally
/// (a simulation per candidate; the benchmark's baseline). Both give the same table.
enum class WcertMethod { kFast, kLinear };

/// Computes a table on `threads` threads (>= 1). `progress(done, total)` is called from the
/// calling thread as cells finish (may be empty).
WcertTable ComputeWcertTable(WcertConfiguration configuration, const WcertGrid& grid, double dt,
                             double delay, int threads,
                             const std::function<void(int, int)>& progress = {},
                             WcertMethod method = WcertMethod::kFast);

}  // namespace heliguard::safety
