// Speed of the closed-loop 6-DOF step (plant + controllers, RK4 at 1 kHz) and its parts.
//
// The real-time factor is reported as the counter `rtf` (simulated seconds per wall second on
// one core). Baselines measured in the same run: the bare plant derivative and a bare RK4 step
// of the plant, so that the share of the controllers is visible whatever the machine's speed.
#include <heliguard/automaton/rk4.h>
#include <heliguard/control/flight_controller.h>
#include <heliguard/dynamics/quadrotor_plant.h>
#include <heliguard/dynamics/wind.h>
#include <heliguard/sim/closed_loop.h>

#include <benchmark/benchmark.h>

#include <memory>

namespace {

namespace hd = heliguard::dynamics;
namespace hctl = heliguard::control;

void BM_ClosedLoopStep(benchmark::State& state) {
  heliguard::sim::ClosedLoopQuadrotor sim(
      hd::QuadrotorParams{}, {}, 1e-3,
      std::make_shared<hd::ConstantWind>(Eigen::Vector3d(-10, -10, 0)));
  sim.Reset(hd::RestState());
  sim.SetWaypoint({500, 500, -100});
  for (auto _ : state) {
    sim.Step();
    benchmark::DoNotOptimize(sim.state().data());
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * sim.step(),
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ClosedLoopStep);

void BM_PlantRk4Step(benchmark::State& state) {
  const hd::QuadrotorPlant plant{hd::QuadrotorParams{}};
  hd::QuadrotorState x = hd::RestState();
  x[3] = 0.2;
  const hd::PlantInput in = plant.InputFromMotors(Eigen::Vector4d::Constant(860.0), {-10, -10, 0});
  heliguard::automaton::Rk4<hd::QuadrotorState> rk4;
  double t = 0.0;
  for (auto _ : state) {
    rk4.Step([&](double, const hd::QuadrotorState& s, hd::QuadrotorState& d) {
      plant.Derivative(s, in, d);
    }, t, 1e-3, x);
    t += 1e-3;
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * 1e-3,
                                             benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PlantRk4Step);

void BM_PlantDerivative(benchmark::State& state) {
  const hd::QuadrotorPlant plant{hd::QuadrotorParams{}};
  hd::QuadrotorState x = hd::RestState(), xdot;
  x[3] = 0.2;
  const hd::PlantInput in = plant.InputFromMotors(Eigen::Vector4d::Constant(860.0), {-10, -10, 0});
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    plant.Derivative(x, in, xdot);
    benchmark::DoNotOptimize(xdot.data());
  }
}
BENCHMARK(BM_PlantDerivative);

void BM_FlightControllerTick(benchmark::State& state) {
  const hd::QuadrotorParams quad;
  hctl::FlightController fc(quad);
  hd::QuadrotorState x = hd::RestState();
  fc.Reset(x);
  fc.SetWaypoint({500, 500, -100});
  for (auto _ : state) {
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(fc.Update(x).motors.motor_speeds.data());
  }
}
BENCHMARK(BM_FlightControllerTick);

}  // namespace

BENCHMARK_MAIN();
