// Avoid-set speed: membership on the inflated set (against the closed-form query), building the
// inflated set, and one Ipopt solve of check 2 with exact Hessians against L-BFGS.
#include <heliguard/reach/avoid_set.h>
#include <heliguard/reach/guarded_set.h>
#include <heliguard/reach/ipopt_validation.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

namespace {

namespace hr = heliguard::reach;

// The Fig. 6 encounter: a = 14 m/s^2, v = 98.3 m/s, r = 20 m; WCERT 0.1 s, 5 m GPS error.
constexpr double kA = 14.0, kV = 98.3, kR = 20.0, kTau = 0.1, kRho = 5.0;

// 4096 relative states spread over the set's bounding region, in random world orientations.
std::vector<hr::RelativeState> States() {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(-40.0, 40.0), y(-40.0, 320.0), ang(-3.14, 3.14);
  std::vector<hr::RelativeState> states;
  for (int i = 0; i < 4096; ++i) {
    const double alpha = ang(rng);
    const Eigen::Vector2d vel = kV * Eigen::Vector2d(std::cos(alpha), std::sin(alpha));
    states.push_back({hr::EncounterFrame::For(vel).ToWorld({x(rng), y(rng)}), vel});
  }
  return states;
}

void BM_GuardedSetContains(benchmark::State& state) {
  const hr::GuardedSet set(hr::AvoidSet(kA, kR), kV, kTau, kRho);
  const std::vector<hr::RelativeState> states = States();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(set.Contains(states[i++ & 4095]));
  }
}
BENCHMARK(BM_GuardedSetContains);

void BM_ClosedFormContains(benchmark::State& state) {
  const hr::AvoidSet set(kA, kR);
  const std::vector<hr::RelativeState> states = States();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(set.Contains(states[i++ & 4095]));
  }
}
BENCHMARK(BM_ClosedFormContains);

// Argument 0: the disk offset; 1: the widened separation (GuardedSetOptions::widen_separation).
void BM_BuildInflatedSet(benchmark::State& state) {
  const hr::AvoidSet avoid(kA, kR);
  hr::GuardedSetOptions options;
  options.widen_separation = state.range(0) == 1;
  for (auto _ : state) {
    const hr::GuardedSet set(avoid, kV, kTau, kRho, options);
    benchmark::DoNotOptimize(set.area());
  }
  state.SetLabel(options.widen_separation ? "widened separation" : "disk offset");
}
BENCHMARK(BM_BuildInflatedSet)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void SolveCheck2(benchmark::State& state, bool quasi_newton) {
  const double a = 5.0, v = 100.0, x0 = 10.0;
  const hr::AvoidSet set(a, kR);
  const double y_cf = set.UpperBoundary(x0, v);
  const double T = set.ManeuverTime(set.HeadingAtOffset(x0, v), v);
  hr::TranscriptionOptions o;
  o.intervals = 200;
  o.quasi_newton = quasi_newton;
  int iterations = 0;
  bool ok = true;
  for (auto _ : state) {
    const hr::MinimalDistanceResult r =
        hr::MinimalManeuverDistance(a, kR, v, x0, 1.3 * T + 0.2 * std::sqrt(kR / a), 1.3 * y_cf, o);
    iterations = r.report.iterations;
    ok = ok && r.report.success;
    benchmark::DoNotOptimize(r.y0);
  }
  state.counters["iterations"] = iterations;
  state.counters["success"] = ok ? 1 : 0;
}

void BM_IpoptCheck2ExactHessian(benchmark::State& state) { SolveCheck2(state, false); }
BENCHMARK(BM_IpoptCheck2ExactHessian)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_IpoptCheck2QuasiNewton(benchmark::State& state) { SolveCheck2(state, true); }
BENCHMARK(BM_IpoptCheck2QuasiNewton)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
