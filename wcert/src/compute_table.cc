// WCERT tables computed on a grid in parallel, each node the worst of its search cases.
#include <heliguard/wcert/compute_table.h>

#include <heliguard/wcert/wcert.h>

#include <heliguard/common/parallel.h>
#include <heliguard/reach/avoid_set.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace heliguard::wcert {

safety::WcertTable ComputeWcertTable(safety::WcertConfiguration configuration, const safety::WcertGrid& grid, double dt, double delay,
                             int threads, const std::function<void(int, int)>& progress, WcertMethod method,
                             const WcertCoverage& coverage) {
  grid.Validate();
  if (!(dt > 0.0) || !(delay >= 0.0) || threads < 1) {
    throw std::invalid_argument("ComputeWcertTable: dt must be > 0, delay >= 0 and threads >= 1");
  }
  if (coverage.directions < 1 || coverage.boundary_points < 1 || (grid.s_max > 0.0 && coverage.directions < 2) ||
      !(coverage.max_wcert > 0.0 && coverage.max_wcert <= 60.0) ||
      !(std::isfinite(coverage.min_separation) && coverage.min_separation > 0.0) ||
      !(coverage.start_acceleration >= 0.0 && coverage.start_acceleration <= 30.0)) {
    throw std::invalid_argument(
        "ComputeWcertTable: directions and boundary_points must be >= 1, directions >= 2 when the grid has air "
        "speeds above 0 (the air velocity's heading must be covered), max_wcert in (0, 60] s, min_separation > 0 m, "
        "start_acceleration in [0, 30] m/s^2");
  }
  safety::WcertTable t;
  t.configuration = configuration;
  t.grid = grid;
  t.dt = dt;
  t.delay = configuration == safety::WcertConfiguration::kRotationalInertiaDragDelay ? delay : 0.0;
  t.directions = coverage.directions;
  t.boundary_points = coverage.boundary_points;
  t.compensate_drag = coverage.compensate_drag;
  t.max_wcert = coverage.max_wcert;
  t.r_min = coverage.min_separation;
  t.start_acceleration = coverage.start_acceleration;
  const int na = grid.a_count(), nv = grid.v_count(), ns = grid.s_count(), total = na * nv * ns;
  t.wcert.assign(static_cast<std::size_t>(total), 0.0);
  const safety::WcertConfiguration simulated =
      configuration == safety::WcertConfiguration::kRotationalInertiaDragDelay ? safety::WcertConfiguration::kRotationalInertiaDrag
                                                                       : configuration;
  const WcertSearch search(simulated, {}, {}, t.r_min);
  std::atomic<int> done{0};
  common::ParallelFor(
      static_cast<std::size_t>(total), threads,
      [&](std::size_t index) {
        const int cell = static_cast<int>(index);
        const double a = grid.a(cell / (nv * ns)), v = grid.v(cell / ns % nv), s = grid.s(cell % ns);
        const double th_c = reach::AvoidSet(a, t.r_min).CriticalAngle(v);
        // At rest the air velocity has no heading: one direction covers it.
        const int directions = s > 0.0 ? coverage.directions : 1;
        double worst = 0.0;
        // In trim and, with start_acceleration, out of trim (OutOfTrimStarts).
        std::vector<WcertCondition> starts;
        for (int d = 0; d < directions; ++d) {
          const double heading = 2.0 * std::numbers::pi * d / directions;
          starts.push_back({s, heading, coverage.compensate_drag});
          if (coverage.start_acceleration > 0.0) {
            for (const WcertCondition& start :
                 OutOfTrimStarts(search.quad(), s, heading, coverage.compensate_drag, coverage.start_acceleration)) {
              starts.push_back(start);
            }
          }
        }
        for (const WcertCondition& condition : starts) {
          for (int b = 0; b < coverage.boundary_points; ++b) {
            const double theta =
                coverage.boundary_points == 1 ? th_c : th_c * b / (coverage.boundary_points - 1);
            try {
              worst = std::max(worst, method == WcertMethod::kFast
                                          ? search.FastSearch(a, v, theta, dt, coverage.max_wcert, condition)
                                          : search.LinearSearch(a, v, theta, dt, coverage.max_wcert, condition));
            } catch (const std::runtime_error& e) {
              std::ostringstream msg;
              msg << e.what() << " at a_max " << a << " m/s^2, v " << v << " m/s, air speed " << s << " m/s heading "
                  << condition.direction * 180.0 / std::numbers::pi << " deg, th/th_c " << theta / th_c
                  << ", start acceleration (" << condition.acceleration.x() << ", " << condition.acceleration.y()
                  << ") m/s^2";
              throw std::runtime_error(msg.str());
            }
          }
        }
        t.wcert[index] = worst;
        done.fetch_add(1);
      },
      [&] {
        if (progress) progress(done.load(), total);
      },
      std::chrono::milliseconds(100));
  return t;
}

}  // namespace heliguard::wcert
