// Safety-controller speed: the decision for 1 and 50 intruders, and the whole Fig. 6 run.
#include <heliguard/dynamics/intruder.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/safety/scenario.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

namespace {

namespace hs = heliguard::safety;
namespace hd = heliguard::dynamics;

// `n` helicopters spread around the ownship, each heard once, then the decision is timed.
void Decide(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  hs::SafetyController safety(hs::SafetyParams{});
  const Eigen::Vector2d own_v(20.0, 20.0);
  for (int i = 0; i < n; ++i) {
    const double bearing = 2.0 * M_PI * i / n;
    hd::AdsbReport r;
    r.address = 0x100000 + static_cast<std::uint32_t>(i);
    r.time_of_applicability = r.time_of_receipt = 0.0;
    r.position_ned = {600.0 * std::cos(bearing), 600.0 * std::sin(bearing), -100.0};
    r.velocity_ned = {-70.0 * std::cos(bearing), -70.0 * std::sin(bearing), 0.0};
    safety.OnReport(r, own_v);
  }
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(safety.Decide(t, {1.0, 2.0}, own_v));
  }
}
BENCHMARK(Decide)->Arg(1)->Arg(50);

void Margin(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  hs::SafetyController safety(hs::SafetyParams{});
  const Eigen::Vector2d own_v(20.0, 20.0);
  for (int i = 0; i < n; ++i) {
    const double bearing = 2.0 * M_PI * i / n;
    hd::AdsbReport r;
    r.address = 0x100000 + static_cast<std::uint32_t>(i);
    r.position_ned = {600.0 * std::cos(bearing), 600.0 * std::sin(bearing), -100.0};
    r.velocity_ned = {-70.0 * std::cos(bearing), -70.0 * std::sin(bearing), 0.0};
    safety.OnReport(r, own_v);
  }
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(safety.Margin(t, {1.0, 2.0}, own_v));
  }
}
BENCHMARK(Margin)->Arg(1)->Arg(50);

void Fig6Run(benchmark::State& state) {
  hs::Scenario s = hs::Fig6Scenario();
  for (auto _ : state) {
    std::unique_ptr<hs::HybridController> hc;
    benchmark::DoNotOptimize(hs::RunScenario(s, hc, false).min_separation);
  }
  state.counters["rtf"] = benchmark::Counter(s.duration * static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(Fig6Run)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
