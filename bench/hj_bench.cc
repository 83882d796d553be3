// Level-set solver speed on Mitchell's Air3D benchmark: 51 x 40 x 50 nodes, horizon 2.8, the
// avoid tube from the capture disk of radius 5. ENO2 + RK2 is the scheme the BEACLS and ToolboxLS
// timings use ("medium" accuracy); WENO5 + RK3 is their "very high". CFL 0.75, global
// Lax-Friedrichs, as their Air3D examples set it.
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/solver.h>

#include <benchmark/benchmark.h>

#include <numbers>
#include <vector>

namespace {

namespace hj = heliguard::reach::hj;

void BM_Air3d(benchmark::State& state) {
  const hj::Grid grid({{-6.0, 20.0, 51, false}, {-10.0, 10.0, 40, false}, {0.0, 2.0 * std::numbers::pi, 50, true}});
  const hj::Air3d game;
  hj::SolverOptions options;
  if (state.range(0) == 1) {
    options.spatial = hj::SpatialScheme::kWeno5;
    options.time = hj::TimeScheme::kRk3;
  }
  options.threads = static_cast<int>(state.range(1));
  hj::LevelSetSolver solver(grid, game, options);
  const std::vector<double> target = hj::DiskTarget(grid, 5.0);
  std::vector<double> value;
  int steps = 0;
  for (auto _ : state) {
    value = target;
    steps = solver.Advance(value, target, 0.0, 2.8).steps;
    benchmark::DoNotOptimize(value.data());
  }
  state.counters["steps"] = steps;
  state.SetLabel(hj::Describe(options));
}
BENCHMARK(BM_Air3d)
    ->ArgNames({"weno5", "threads"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({0, 2})
    ->Args({1, 2})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
