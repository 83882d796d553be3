// Level-set solver speed on Mitchell's Air3D benchmark: 51 x 40 x 50 nodes, horizon 2.8, the
// avoid tube from the capture disk of radius 5. ENO2 + RK2 is the scheme the BEACLS and ToolboxLS
// timings use ("medium" accuracy); WENO5 + RK3 is their "very high". CFL 0.75, global
// Lax-Friedrichs, as their Air3D examples set it. And the online query a safety decision would
// make of a maneuvering helicopter's four-axis value function: its value, and value and gradient.
#include <heliguard/reach/hj/encounter_tube.h>
#include <heliguard/reach/hj/games.h>
#include <heliguard/reach/hj/solver.h>

#include <benchmark/benchmark.h>

#include <array>
#include <numbers>
#include <random>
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

// A maneuvering tube at the test's size (intruder speed 2, turn rate 0.2; 69 x 49 x 19 x 19
// nodes), queried at 4096 random states inside its box.
const hj::ValueFunction& QueryTube() {
  static const hj::ValueFunction tube = [] {
    hj::ManeuveringTubeOptions o;
    o.maneuvers = {2.0, 0.0, 0.2};
    o.x_lo = -2.5;
    o.x_hi = 6.0;
    o.y_max = 3.0;
    o.q_max = 2.2;
    o.solver.threads = 2;
    return hj::SolveManeuveringTube(o);
  }();
  return tube;
}

std::vector<std::array<double, 4>> QueryStates() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(-2.4, 5.9), y(-2.9, 2.9), q(-2.1, 2.1);
  std::vector<std::array<double, 4>> states(4096);
  for (auto& s : states) s = {x(rng), y(rng), q(rng), q(rng)};
  return states;
}

void BM_ManeuveringValue(benchmark::State& state) {
  const hj::ValueFunction& tube = QueryTube();
  const auto states = QueryStates();
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(tube.ValueAt(states[i++ & 4095].data()));
}
BENCHMARK(BM_ManeuveringValue);

void BM_ManeuveringValueAndGradient(benchmark::State& state) {
  const hj::ValueFunction& tube = QueryTube();
  const auto states = QueryStates();
  std::size_t i = 0;
  double gradient[4];
  for (auto _ : state) {
    benchmark::DoNotOptimize(tube.GradientAt(states[i++ & 4095].data(), gradient));
    benchmark::DoNotOptimize(gradient);
  }
}
BENCHMARK(BM_ManeuveringValueAndGradient);

}  // namespace

BENCHMARK_MAIN();
