// Campaign speed: encounters per second on one core (both models), and the whole program on 1
// and 2 MPI ranks (wall clock, one thread per rank), for the scaling.
#include <heliguard/automaton/rk4.h>
#include <heliguard/campaign/campaign.h>
#include <heliguard/dynamics/quadrotor_plant.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace hc = heliguard::campaign;

// The campaign's default: the flight-condition table shipped in campaign/data/wcert.
std::shared_ptr<const heliguard::safety::WcertTable> Table() {
  static const auto table =
      std::make_shared<const heliguard::safety::WcertTable>(heliguard::safety::WcertTable::Read(HELIGUARD_WCERT_TABLE));
  return table;
}

// And its tables for the widened sets, in campaign/data/wcert/widened.
const std::vector<std::shared_ptr<const heliguard::safety::WcertTable>>& WidenedTables() {
  static const auto tables =
      heliguard::safety::ReadWcertTables(heliguard::safety::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR));
  return tables;
}

// And its tables for maneuvers that start out of trim, in campaign/data/wcert/out_of_trim.
const std::vector<std::shared_ptr<const heliguard::safety::WcertTable>>& OutOfTrimTables() {
  static const auto tables =
      heliguard::safety::ReadWcertTables(heliguard::safety::WcertTableFiles(HELIGUARD_OUT_OF_TRIM_WCERT_DIR));
  return tables;
}

// Flies encounters 0 to 399 of a campaign, one per iteration, the same 400 in every run (the
// mix of conflicts and clear passes of the campaign itself). Arguments: the model, and the
// inflation (0: the disk offset, which the campaign used before; 1: the widened separation, its
// default); either with the out-of-trim tables, as the campaign flies.
void BM_Encounter(benchmark::State& state) {
  hc::CampaignParams p;
  p.model = static_cast<hc::ModelKind>(state.range(0));
  p.wcert_table = Table();
  p.widen_separation = state.range(1) == 1;
  if (p.widen_separation) p.widened_wcert_tables = WidenedTables();
  p.out_of_trim_tables = OutOfTrimTables();
  if (p.model == hc::ModelKind::kRotorcraft) {
    p.rotorcraft = std::make_shared<const hc::EncounterModel>(hc::EncounterModel::Load(HELIGUARD_MODEL_FILE));
  }
  long i = 0;
  double simulated = 0.0;
  for (auto _ : state) {
    hc::FlightDetails details;
    benchmark::DoNotOptimize(hc::Fly(hc::MakeEncounter(p, i++ % 400), details));
    for (const auto& [mode, seconds] : details.time_in_mode) simulated += seconds;
  }
  state.SetLabel(std::string(hc::ModelName(p.model)) + (p.widen_separation ? ", widened" : ", disk offset"));
  state.SetItemsProcessed(state.iterations());
  // The flight's simulated seconds per encounter (the early stop included), for the ratio to
  // BM_PlantRk4Flight.
  state.counters["simulated_s"] = simulated / static_cast<double>(std::max<long>(1, state.iterations()));
}
BENCHMARK(BM_Encounter)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond)->Iterations(400);

// The baseline: the 6-DOF plant alone, RK4 at the campaign's 2 ms step with the motor speeds
// held, over 35 s of flight (the ratio of an encounter to it is the cost of everything else:
// controllers, tracks, guarded sets, the early stop's checks). It turns slowly in yaw, so that
// every RK4 stage sees a new attitude, as in flight (sin and cos of zero are cheaper).
void BM_PlantRk4Flight(benchmark::State& state) {
  namespace hd = heliguard::dynamics;
  const hd::QuadrotorPlant plant{hd::QuadrotorParams{}};
  const hd::PlantInput in = plant.InputFromMotors(Eigen::Vector4d::Constant(860.0), {-10, -10, 0});
  heliguard::automaton::Rk4<hd::QuadrotorState> rk4;
  constexpr double kStep = 0.002, kFlight = 35.0;
  for (auto _ : state) {
    hd::QuadrotorState x = hd::RestState();
    x[hd::kBodyRateIndex + 2] = 0.5;  // rad/s
    for (long k = 0; k < std::lround(kFlight / kStep); ++k) {
      rk4.Step([&](double, const hd::QuadrotorState& s, hd::QuadrotorState& d) { plant.Derivative(s, in, d); },
               0.0, kStep, x);
    }
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["simulated_s"] = kFlight;
}
BENCHMARK(BM_PlantRk4Flight)->Unit(benchmark::kMillisecond);

// The campaign program on K ranks, 200 encounters from scratch.
void BM_CampaignRanks(benchmark::State& state) {
  const int ranks = static_cast<int>(state.range(0));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "heliguard_campaign_bench";
  for (auto _ : state) {
    state.PauseTiming();
    std::filesystem::remove_all(dir);
    state.ResumeTiming();
    const std::string command = "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 " HELIGUARD_MPIEXEC " -n " +
                                std::to_string(ranks) + " " HELIGUARD_CAMPAIGN " --encounters 200 --kinematic --threads 1 --out " +
                                dir.string() + " > /dev/null 2>&1";
    if (std::system(command.c_str()) != 0) {
      state.SkipWithError("the campaign program failed");
      break;
    }
  }
  std::filesystem::remove_all(dir);
  state.SetItemsProcessed(state.iterations() * 200);
}
BENCHMARK(BM_CampaignRanks)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
