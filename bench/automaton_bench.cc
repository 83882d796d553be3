// Cost of the hybrid engine: a run with no guards against the bare integrator, and the rate of
// localized events on a bouncing ball.
//
// Both runs of the first pair integrate the same Mode (the Lorenz system, a cheap flow, so that
// the engine's own overhead is as visible as it can be) with the same Dormand-Prince options
// over the same interval; the bare run calls DormandPrince54::Integrate directly.
#include <heliguard/automaton/dormand_prince.h>
#include <heliguard/automaton/simulator.h>

#include <benchmark/benchmark.h>

#include <memory>

namespace {

namespace ha = heliguard::automaton;

class Lorenz final : public ha::Mode {
 public:
  std::string_view name() const override { return "lorenz"; }
  Eigen::Index state_size() const override { return 3; }
  void Flow(double, const ha::Vector& x, const ha::Vector&, ha::Vector& xd) const override {
    xd[0] = 10.0 * (x[1] - x[0]);
    xd[1] = x[0] * (28.0 - x[2]) - x[1];
    xd[2] = x[0] * x[1] - (8.0 / 3.0) * x[2];
  }
};

constexpr double kSpan = 20.0;  // s of simulated time per run

ha::DormandPrinceOptions Options() {
  ha::DormandPrinceOptions o;
  o.relative_tolerance = 1e-9;
  o.absolute_tolerance = 1e-9;
  return o;
}

void BM_BareDormandPrince(benchmark::State& state) {
  const Lorenz mode;
  const ha::Vector none;
  ha::DormandPrince54<ha::Vector> dp(Options(), 3);
  long steps = 0;
  for (auto _ : state) {
    ha::Vector x{{1.0, 1.0, 1.0}};
    double h = 0.0;
    dp.Reset();
    const auto stats = dp.Integrate(
        [&](double t, const ha::Vector& s, ha::Vector& d) { mode.Flow(t, s, none, d); }, 0.0, kSpan,
        x, h);
    steps = stats.accepted_steps;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_BareDormandPrince)->Unit(benchmark::kMicrosecond);

void EngineRun(benchmark::State& state, bool record) {
  ha::HybridAutomaton a;
  a.AddMode(std::make_shared<Lorenz>());
  ha::SimulatorOptions o;
  o.dormand_prince = Options();
  o.record_steps = record;
  ha::Simulator sim(a, o);
  for (auto _ : state) {
    sim.Initialize("lorenz", 0.0, ha::Vector{{1.0, 1.0, 1.0}});
    sim.AdvanceTo(kSpan);
    benchmark::DoNotOptimize(sim.state().x.data());
  }
  state.counters["steps"] = static_cast<double>(sim.accepted_steps());
}

void BM_EngineNoGuards(benchmark::State& state) { EngineRun(state, false); }
BENCHMARK(BM_EngineNoGuards)->Unit(benchmark::kMicrosecond);

void BM_EngineNoGuardsRecording(benchmark::State& state) { EngineRun(state, true); }
BENCHMARK(BM_EngineNoGuardsRecording)->Unit(benchmark::kMicrosecond);

// Elastic ball dropped from 5 cm: a bounce every 0.2 s, 1000 bounces per run. The counter
// `events` is events localized (and fired) per wall-clock second.
void BallRun(benchmark::State& state, ha::SimulatorOptions::Integrator integrator) {
  ha::HybridAutomaton a;
  a.AddMode(std::make_shared<ha::LambdaMode>(
      "flight", 2, [](double, const ha::Vector& x, const ha::Vector&, ha::Vector& xd) {
        xd[0] = x[1];
        xd[1] = -9.81;
      }));
  a.AddTransition({.name = "bounce", .source = "flight", .target = "flight",
                   .guard = {.function = [](double, const ha::Vector& x, const ha::Vector&) { return x[0]; }},
                   .reset = [](double, const ha::Vector& pre, ha::Vector&, ha::Vector& post) {
                     post[0] = pre[0];
                     post[1] = -pre[1];
                   }});
  ha::SimulatorOptions o;
  o.integrator = integrator;
  o.rk4_step = 0.01;
  o.record_steps = false;
  ha::Simulator sim(a, o);
  long events = 0;
  for (auto _ : state) {
    sim.Initialize("flight", 0.0, ha::Vector{{0.05, 0.0}});
    sim.AdvanceTo(200.0);
    events += static_cast<long>(sim.events().size());
  }
  state.counters["events"] = benchmark::Counter(static_cast<double>(events), benchmark::Counter::kIsRate);
  state.counters["steps_per_event"] =
      static_cast<double>(sim.accepted_steps()) / static_cast<double>(sim.events().size());
}

void BM_BallEventsDormandPrince(benchmark::State& state) {
  BallRun(state, ha::SimulatorOptions::Integrator::kDormandPrince);
}
BENCHMARK(BM_BallEventsDormandPrince)->Unit(benchmark::kMillisecond);

void BM_BallEventsRk4(benchmark::State& state) { BallRun(state, ha::SimulatorOptions::Integrator::kRk4); }
BENCHMARK(BM_BallEventsRk4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
