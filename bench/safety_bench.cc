// Safety-controller speed: the decision for 1 and 50 intruders (closed form, and rotorcraft
// guarded by the maneuvering set too), the heading check at an activation, and the whole
// Fig. 6 run. The maneuvering set's tables
// are read from the directory $HELIGUARD_MANEUVERING_TABLES (as examples/campaign
// --maneuvering-tables writes them), else computed first (minutes).
#include <heliguard/dynamics/intruder.h>
#include <heliguard/safety/maneuver_prediction.h>
#include <heliguard/safety/safety_controller.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario.h>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

namespace {

namespace hs = heliguard::safety;
namespace hd = heliguard::dynamics;
namespace hsim = heliguard::sim;

const Eigen::Vector2d kOwnVelocity(20.0, 20.0);

// `n` helicopters spread around the ownship 600 m out, all closing at 70 m/s, each heard once.
std::unique_ptr<hs::SafetyController> Surrounded(int n) {
  auto safety = std::make_unique<hs::SafetyController>(hs::SafetyParams{});
  for (int i = 0; i < n; ++i) {
    const double bearing = 2.0 * M_PI * i / n;
    hd::AdsbReport r;
    r.address = 0x100000 + static_cast<std::uint32_t>(i);
    r.position_ned = {600.0 * std::cos(bearing), 600.0 * std::sin(bearing), -100.0};
    r.velocity_ned = {-70.0 * std::cos(bearing), -70.0 * std::sin(bearing), 0.0};
    safety->OnReport(r, kOwnVelocity);
  }
  return safety;
}

std::shared_ptr<const heliguard::reach::ManeuveringAvoidSet> Tables() {
  static const auto tables = [] {
    const heliguard::reach::ManeuveringSetParams p;
    const char* dir = std::getenv("HELIGUARD_MANEUVERING_TABLES");
    if (dir != nullptr) return heliguard::reach::ManeuveringAvoidSet::Load(dir, p);
    std::fprintf(stderr, "safety_bench: computing the maneuvering set's tables\n");
    return heliguard::reach::ManeuveringAvoidSet::Compute(p);
  }();
  return tables;
}

// `n` rotorcraft around the ownship 150 m out (inside the tables' boxes), closing at 60 m/s,
// their reports 1.5 s old: each decision reads the closed form and five heading samples.
std::unique_ptr<hs::SafetyController> RotorcraftAround(int n) {
  hs::SafetyParams p;
  p.maneuvering = Tables();
  auto safety = std::make_unique<hs::SafetyController>(p);
  for (int i = 0; i < n; ++i) {
    const double bearing = 2.0 * M_PI * i / n;
    hd::AdsbReport r;
    r.address = 0x100000 + static_cast<std::uint32_t>(i);
    r.emitter_category = hd::kEmitterRotorcraft;
    r.time_of_applicability = -1.5;
    r.time_of_receipt = 0.0;
    r.position_ned = {150.0 * std::cos(bearing), 150.0 * std::sin(bearing), -100.0};
    r.velocity_ned = {-40.0 * std::cos(bearing), -40.0 * std::sin(bearing), 0.0};
    safety->OnReport(r, kOwnVelocity);
  }
  return safety;
}

void DecideRotorcraft(benchmark::State& state) {
  const auto safety = RotorcraftAround(static_cast<int>(state.range(0)));
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-6;
    benchmark::DoNotOptimize(safety->Decide(t, {1.0, 2.0}, kOwnVelocity));
  }
  state.counters["per_intruder"] =
      benchmark::Counter(static_cast<double>(state.iterations() * state.range(0)),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(DecideRotorcraft)->Arg(1)->Arg(50);

void MarginRotorcraft(benchmark::State& state) {
  const auto safety = RotorcraftAround(static_cast<int>(state.range(0)));
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-6;
    benchmark::DoNotOptimize(safety->Margin(t, {1.0, 2.0}, kOwnVelocity));
  }
}
BENCHMARK(MarginRotorcraft)->Arg(1)->Arg(50);

void Decide(benchmark::State& state) {
  const auto safety = Surrounded(static_cast<int>(state.range(0)));
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(safety->Decide(t, {1.0, 2.0}, kOwnVelocity));
  }
}
BENCHMARK(Decide)->Arg(1)->Arg(50);

void Margin(benchmark::State& state) {
  const auto safety = Surrounded(static_cast<int>(state.range(0)));
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    benchmark::DoNotOptimize(safety->Margin(t, {1.0, 2.0}, kOwnVelocity));
  }
}
BENCHMARK(Margin)->Arg(1)->Arg(50);

// The heading check at an activation (ChooseHeading): Arg 0, eq. 6's heading kept (one
// prediction: a crossing it passes clear); Arg 1, replaced (a chase: eq. 6's and 72 more).
void ChooseHeading(benchmark::State& state) {
  const hs::ManeuverModel m{13.3, hs::MaxManeuverForce({}), 0.5 / 1.5, true, Eigen::Vector2d::Zero()};
  const bool chase = state.range(0) == 1;
  const Eigen::Vector2d p = chase ? Eigen::Vector2d(400.0, 5.0) : Eigen::Vector2d(0.0, -500.0);
  const Eigen::Vector2d own = chase ? Eigen::Vector2d(25.0, 0.0) : Eigen::Vector2d(0.0, 0.0);
  const Eigen::Vector2d heli = chase ? Eigen::Vector2d(60.0, 0.0) : Eigen::Vector2d(0.0, -40.0);
  for (auto _ : state) benchmark::DoNotOptimize(hs::ChooseHeading(m, 0.0, 30.0, 5.0, p, own, heli).heading);
}
BENCHMARK(ChooseHeading)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void Fig6Run(benchmark::State& state) {
  hsim::Scenario s = hsim::Fig6Scenario();
  for (auto _ : state) {
    std::unique_ptr<hsim::HybridController> hc;
    benchmark::DoNotOptimize(hsim::RunEncounter(s, {.baseline = hsim::Baseline::kNone}, nullptr, &hc).min_separation);
  }
  state.counters["rtf"] = benchmark::Counter(s.duration * static_cast<double>(state.iterations()),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(Fig6Run)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
