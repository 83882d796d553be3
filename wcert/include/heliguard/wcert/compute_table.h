// Computing a WCERT table: the worst-case search of wcert.h on every node of a grid, in parallel.
#pragma once

#include <heliguard/safety/wcert_table.h>

#include <functional>

namespace heliguard::wcert {


/// How each cell is searched: one simulation per cell (the default), or Algorithm 1 literally
/// (a simulation per candidate; the benchmark's baseline). Both give the same table.
enum class WcertMethod { kFast, kLinear };

/// What a flight-condition table takes the worst of (see WcertTable), and the separation its
/// maneuvers keep; the defaults are the paper's case.
struct WcertCoverage {
  int directions = 1;
  int boundary_points = 1;
  bool compensate_drag = false;
  double max_wcert = 5.0;  ///< s: a node that needs more fails the computation
  double min_separation = 20.0;  ///< r_min, m, > 0 (WcertTable::r_min)
  /// m/s^2, in [0, 30]: also the starts out of trim at this acceleration (WcertTable::start_acceleration)
  double start_acceleration = 0.0;
};

/// Computes a table on `threads` threads (>= 1). `progress(done, total)` is called from the
/// calling thread as cells finish (may be empty). Throws std::invalid_argument for a grid with
/// air speeds above 0 and one direction (the heading would not be covered), or an r_min that is
/// not positive.
safety::WcertTable ComputeWcertTable(safety::WcertConfiguration configuration, const safety::WcertGrid& grid, double dt,
                             double delay, int threads,
                             const std::function<void(int, int)>& progress = {},
                             WcertMethod method = WcertMethod::kFast, const WcertCoverage& coverage = {});

}  // namespace heliguard::wcert
