// WCERT tables: the full default table (a_max 5..15 step 0.5, v 50..100 step 2.5, four
// configurations) with one simulation per cell, against Algorithm 1's linear search on the same
// cells, both on all cores.
#include <heliguard/safety/wcert_table.h>
#include <heliguard/wcert/compute_table.h>

#include <benchmark/benchmark.h>

#include <thread>

namespace {

namespace hs = heliguard::safety;
namespace hwcert = heliguard::wcert;

void FullTable(benchmark::State& state, hwcert::WcertMethod method) {
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  for (auto _ : state) {
    for (hs::WcertConfiguration c : {hs::WcertConfiguration::kKinematic, hs::WcertConfiguration::kRotationalInertia,
                                     hs::WcertConfiguration::kRotationalInertiaDrag,
                                     hs::WcertConfiguration::kRotationalInertiaDragDelay}) {
      const double dt = c == hs::WcertConfiguration::kRotationalInertia || c == hs::WcertConfiguration::kKinematic ? 0.02 : 0.05;
      benchmark::DoNotOptimize(hwcert::ComputeWcertTable(c, hs::WcertGrid{}, dt, 2.0, threads, {}, method).wcert.data());
    }
  }
  state.counters["threads"] = threads;
}

void BM_FullTableOneSimulationPerCell(benchmark::State& state) { FullTable(state, hwcert::WcertMethod::kFast); }
BENCHMARK(BM_FullTableOneSimulationPerCell)->Unit(benchmark::kSecond)->Iterations(3);

void BM_FullTableAlgorithmOne(benchmark::State& state) { FullTable(state, hwcert::WcertMethod::kLinear); }
BENCHMARK(BM_FullTableAlgorithmOne)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
