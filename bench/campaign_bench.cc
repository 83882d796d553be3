// Campaign speed: encounters per second on one core (both models), and the whole program on 1
// and 2 MPI ranks (wall clock, one thread per rank), for the scaling.
#include <heliguard/campaign/campaign.h>

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

namespace hc = heliguard::campaign;

// The campaign's default: the flight-condition table shipped in campaign/data/wcert.
std::shared_ptr<const heliguard::safety::WcertTable> Table() {
  static const auto table =
      std::make_shared<const heliguard::safety::WcertTable>(heliguard::safety::WcertTable::Read(HELIGUARD_WCERT_TABLE));
  return table;
}

// Flies encounters 0, 1, 2, ... of a campaign, one per iteration (the mix of conflicts and
// clear passes of the campaign itself).
void BM_Encounter(benchmark::State& state) {
  hc::CampaignParams p;
  p.model = static_cast<hc::ModelKind>(state.range(0));
  p.wcert_table = Table();
  if (p.model == hc::ModelKind::kRotorcraft) {
    p.rotorcraft = std::make_shared<const hc::EncounterModel>(hc::EncounterModel::Load(HELIGUARD_MODEL_FILE));
  }
  long i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(hc::Fly(hc::MakeEncounter(p, i++ % 400)));
  state.SetLabel(hc::ModelName(p.model));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_Encounter)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MinTime(5.0);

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
