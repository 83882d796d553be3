// Monte Carlo safety campaigns: many encounters, each a pure function of (seed, index), flown
// with the full 6-DOF hybrid controller, on threads and (when started by mpirun) MPI ranks.
//
//   campaign --encounters N [--model assumption|rotorcraft] [--out DIR] [--seed S] [--threads T]
//            [--wcert-table FILE.json | --kinematic] [--paper-maneuver] [--paper-exit] [--disk-inflation]
//            [--eq6-heading] [--model-file FILE] [--vertical] [--ranges "name=lo,hi;..."] [--maneuvering-tables DIR2]
//            [--unmitigated] [--r-min R]
//   campaign --replay I [--out DIR] [--export-daa FILE [--reference LAT,LON,H]] ...   (the same
//            flags: reruns encounter I with full outputs; with --export-daa also writes it, without
//            avoidance, as a DAIDALUS .daa file)
//
// DIR (out/campaign) gets results.csv (one row per encounter, appended as they finish, in any
// order; a killed campaign resumes from it), campaign.json (what the campaign is, checked on
// resume), encounters.csv (the rows by index), summary.json, and PNG plots with their CSV:
// min_separation.png, violations.png, navigation_delay.png. The maneuver compensates drag and
// the reaction time comes from the flight-condition table in campaign/data/wcert (for
// --r-min 152.4, the one in campaign/data/wcert/nmac) unless --wcert-table names another; with
// --paper-maneuver (and no --wcert-table) the campaign computes the paper's RI + drag table (at
// rest) for its grid into DIR once (wcert_table.json).
// With --maneuvering-tables the helicopters are also guarded by the maneuvering set
// (docs/reachability.md), its tables read from DIR2, or computed into it first if it has none.
// With --unmitigated every encounter is also flown without avoidance, and summary.json gives
// the risk ratios of ASTM F3442's near mid-air collision and loss of well clear.
#include <heliguard/campaign/campaign.h>
#include <heliguard/campaign/daa_export.h>
#include <heliguard/campaign/fly_all.h>
#include <heliguard/campaign/report.h>
#include <heliguard/campaign/results.h>
#include <heliguard/common/parallel.h>
#include <heliguard/safety/wcert_table.h>
#include <heliguard/wcert/compute_table.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>

#include "support/cli.h"
#include "support/encounter_outputs.h"
#include "support/mpi_world.h"

namespace {

namespace hc = heliguard::campaign;
namespace hs = heliguard::safety;
namespace ex = heliguard::examples;
namespace hsim = heliguard::sim;
namespace hwcert = heliguard::wcert;
namespace fs = std::filesystem;
using ex::World;

struct Setup {
  hc::CampaignParams params;
  std::string identity;  // what must match to resume
  std::string wcert_source;
};

Setup MakeSetup(const ex::CommandLine& cli, const fs::path& out, const World& world) {
  Setup s;
  hc::CampaignParams& p = s.params;
  p.model = hc::ParseModel(cli.String("model"));
  p.seed = static_cast<std::uint64_t>(cli.Integer("seed", 0, 1 << 30));
  p.kinematic = cli.Switch("kinematic");
  p.compensate_drag = !cli.Switch("paper-maneuver");
  p.checked_exit = !cli.Switch("paper-exit");
  p.widen_separation = !cli.Switch("disk-inflation");
  p.drag_limited_heading = !cli.Switch("eq6-heading");
  p.vertical = cli.Switch("vertical");
  p.fly_unmitigated = cli.Switch("unmitigated");
  p.min_separation = cli.Number("r-min", 0.0, 1000.0, true);
  try {
    hc::ApplyRanges(cli.String("ranges"), p);
  } catch (const std::invalid_argument& e) {
    throw ex::UsageError(std::string("--") + e.what());
  }
  std::string model_file;
  if (p.model == hc::ModelKind::kRotorcraft) {
    model_file = cli.String("model-file");
    p.rotorcraft = std::make_shared<const hc::EncounterModel>(hc::EncounterModel::Load(model_file));
  }
  if (p.kinematic) {
    if (!cli.String("wcert-table").empty()) throw ex::UsageError("--kinematic and --wcert-table exclude each other");
    s.wcert_source = "none: the purely kinematic boundary (WCERT 0, no inflation)";
  } else if (!cli.String("wcert-table").empty() || p.compensate_drag) {
    // The drag-compensating maneuver: the flight-condition table shipped in campaign/data/wcert
    // for r_min 20 m (with its widened ones), or in .../nmac for ASTM F3442's NMAC distance.
    const bool nmac = p.min_separation == heliguard::sim::kNearMidAirCollision.horizontal;
    const std::string table = !cli.String("wcert-table").empty() ? cli.String("wcert-table")
                              : nmac ? HELIGUARD_NMAC_WCERT_TABLE : HELIGUARD_DEFAULT_WCERT_TABLE;
    p.wcert_table = std::make_shared<const hs::WcertTable>(hs::WcertTable::Read(table));
    s.wcert_source = table;
    if (table == HELIGUARD_DEFAULT_WCERT_TABLE) {
      p.widened_wcert_tables = hs::ReadWcertTables(hs::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR));
      if (!cli.Switch("in-trim")) {
        p.out_of_trim_tables = hs::ReadWcertTables(hs::WcertTableFiles(HELIGUARD_OUT_OF_TRIM_WCERT_DIR));
      }
    }
  } else {
    // The paper's maneuver and its table (RI + drag, at rest, head-on) over the campaign's
    // range of a_max and closing speeds, computed once into DIR. It says nothing of cruise: the
    // campaign flies it at the air speed 0 it covers.
    const fs::path json = out / "wcert_table.json";
    if (world.rank() == 0 && !fs::exists(json)) {
      hs::WcertGrid grid;
      grid.v_min = 5.0;
      grid.v_max = 115.0;
      std::fprintf(stderr, "campaign: computing the WCERT table (RI + drag, a_max 5..15, v 5..115 m/s) into %s\n",
                   json.string().c_str());
      hwcert::WcertCoverage coverage;
      coverage.min_separation = p.min_separation;
      const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
      const hs::WcertTable t = hwcert::ComputeWcertTable(hs::WcertConfiguration::kRotationalInertiaDrag, grid, 0.05, 0.0,
                                                     threads, {}, hwcert::WcertMethod::kFast, coverage);
      t.Write(out / "wcert_table.csv.partial", out / "wcert_table.json.partial", "wcert_table.csv");
      fs::rename(out / "wcert_table.csv.partial", out / "wcert_table.csv");
      fs::rename(out / "wcert_table.json.partial", json);
    }
    world.Barrier();
    p.wcert_table = std::make_shared<const hs::WcertTable>(hs::WcertTable::Read(json));
    s.wcert_source = json.string();
  }
  if (!cli.String("maneuvering-tables").empty()) {
    if (p.max_acceleration.lo != p.max_acceleration.hi) {
      throw ex::UsageError("--maneuvering-tables: its tables are for one a_max; give --ranges max_acceleration=A,A");
    }
    heliguard::reach::ManeuveringSetParams m;
    m.max_acceleration = p.max_acceleration.lo;
    m.min_separation = p.min_separation;
    m.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    const fs::path dir = cli.String("maneuvering-tables");
    if (world.rank() == 0 && !fs::exists(dir / "maneuvering_01.hjv")) {
      std::fprintf(stderr, "campaign: computing the maneuvering set's tables (a_max %g m/s^2) into %s\n",
                   m.max_acceleration, dir.string().c_str());
      heliguard::reach::ManeuveringAvoidSet::Compute(m)->Save(dir);
    }
    world.Barrier();
    m.threads = 1;  // not part of what the tables are
    p.maneuvering = heliguard::reach::ManeuveringAvoidSet::Load(dir, m);
  }
  p.Validate();
  s.identity = hc::CampaignIdentity(p, model_file, p.kinematic ? std::string() : s.wcert_source);
  return s;
}

int Replay(const ex::CommandLine& cli, const Setup& setup) {
  const long index = cli.Integer("replay", 0, 2000000000);
  const std::vector<double> reference = cli.Numbers("reference", 3);
  try {
    heliguard::traffic::ValidateGeodetic({reference[0], reference[1], reference[2]}, "--reference");
  } catch (const std::invalid_argument& e) {
    throw ex::UsageError(e.what());
  }
  const hc::Encounter e = hc::MakeEncounter(setup.params, index);
  ex::OutputDir out(cli.String("out") + "/replay-" + std::to_string(index));
  ex::EncounterWriter writer(out, e.scenario);
  std::unique_ptr<hsim::HybridController> controller;
  const hsim::EncounterResult r = hsim::RunEncounter(e.scenario, {}, &writer, &controller);
  writer.Finish(r, *controller);
  const hc::EncounterRow row = hc::Fly(e);
  if (!cli.String("export-daa").empty()) {
    // The encounter without avoidance, as DAIDALUS reads it.
    const std::string path = cli.String("export-daa");
    hc::WriteEncounterDaa(e, heliguard::traffic::LocalNed({reference[0], reference[1], reference[2]}), path);
    std::printf("  encounter %ld without avoidance written to %s (DAIDALUS .daa, origin %s)\n", index, path.c_str(),
                cli.String("reference").c_str());
  }
  std::printf("heliguard campaign --replay %ld (%s model, seed %llu)\n  %s\n  %s\n", index,
              hc::ModelName(setup.params.model), static_cast<unsigned long long>(setup.params.seed),
              hc::RowHeader().c_str(), hc::FormatRow(row).c_str());
  std::printf("  minimum separation %.1f m at %.2f s: %s; outputs in %s/replay-%ld\n", r.min_separation,
              r.min_separation_time, r.separation_violated ? "VIOLATED" : "kept", cli.String("out").c_str(), index);
  return 0;
}

int Run(const ex::CommandLine& cli, const World& world) {
  if (!cli.String("export-daa").empty() && cli.String("replay").empty()) {
    throw ex::UsageError("--export-daa needs --replay I (the encounter to write)");
  }
  const fs::path out = cli.String("out");
  if (world.rank() == 0) fs::create_directories(out);
  world.Barrier();
  const Setup setup = MakeSetup(cli, out, world);
  if (!cli.String("replay").empty()) return world.rank() == 0 ? Replay(cli, setup) : 0;
  const long n = cli.Integer("encounters", 1, 2000000000);
  const int threads = cli.String("threads").empty()
                          ? (world.size() > 1 ? 1 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())))
                          : cli.Integer("threads", 1, 256);
  const fs::path results = out / "results.csv";

  std::vector<long> todo;
  long already = 0;
  if (world.rank() == 0) {
    if (fs::exists(results) && !fs::exists(out / "campaign.json")) {
      throw std::invalid_argument(results.string() + " exists without campaign.json: not known to be this campaign's rows;"
                                  " use another --out");
    }
    hc::CheckIdentity(out, setup.identity);
    bool cut = false;
    const std::map<long, hc::EncounterRow> done = hc::ReadResults(results, true, &cut);
    if (cut) std::fprintf(stderr, "campaign: %s: the last row is incomplete (a killed run); it is flown again\n",
                          results.string().c_str());
    for (const auto& [i, row] : done) {
      if (row.draw.seed != hc::EncounterSeed(setup.params, i)) {
        throw std::invalid_argument(results.string() + ": the row of encounter " + std::to_string(i) +
                                    " has another seed than this campaign gives it");
      }
    }
    for (long i = 0; i < n; ++i) {
      if (!done.count(i)) todo.push_back(i);
    }
    already = n - static_cast<long>(todo.size());
    if (!fs::exists(results) || fs::file_size(results) == 0) std::ofstream(results) << hc::RowHeader() << '\n';
    if (already > 0) std::fprintf(stderr, "campaign: resuming: %ld of %ld encounters already flown\n", already, n);
  }
  world.Broadcast(todo);
  // Rank r flies every size()-th encounter of the list, from the r-th.
  std::vector<long> mine;
  for (std::size_t j = static_cast<std::size_t>(world.rank()); j < todo.size(); j += static_cast<std::size_t>(world.size())) {
    mine.push_back(todo[j]);
  }
  if (world.rank() == 0) {
    std::ofstream file(results, std::ios::app | std::ios::binary);
    heliguard::common::Progress progress("", n, already, "encounters");
    int remote_done = 0;
    const hc::RemoteRows remote = [&](const hc::RowSink& sink) {
      std::string row;
      while (world.Receive(row, remote_done)) {
        if (!row.empty()) sink(row);
      }
      return remote_done == world.size() - 1;
    };
    hc::FlyAll(setup.params, mine, threads,
               [&](const std::string& row) {
                 file << row << '\n' << std::flush;  // a whole line at a time: a kill cuts at most the last
                 if (!file) throw std::runtime_error("cannot write " + results.string());
                 progress.Step();
               },
               world.size() > 1 ? remote : hc::RemoteRows());
    file.close();
    std::vector<hc::EncounterRow> rows;
    for (const auto& [i, row] : hc::ReadResults(results, false)) {
      if (i < n) rows.push_back(row);
    }
    const hc::Summary s = hc::WriteReport(
        out, {setup.identity, setup.params.model, setup.params.seed, setup.wcert_source, setup.params.min_separation},
        rows);
    std::printf("heliguard campaign: %ld encounters (%s model), WCERT from %s\n%s  outputs in %s\n", s.encounters,
                hc::ModelName(setup.params.model), setup.wcert_source.c_str(), hc::SummaryText(s).c_str(),
                out.string().c_str());
  } else {
    hc::FlyAll(setup.params, mine, threads, [&](const std::string& row) { world.Send(row); });
    world.Send("");  // done
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  World world(argc, argv);
  ex::CommandLine cli("campaign");
  cli.AddValue("encounters", "1000", "number of encounters (indices 0 .. N-1)");
  cli.AddValue("model", "assumption", "assumption (constant-velocity helicopters) or rotorcraft (the MIT LL model)");
  cli.AddValue("out", "out/campaign", "output directory (a campaign resumes from its results.csv)");
  cli.AddValue("seed", "1", "campaign seed: encounter i is a function of (seed, i)");
  cli.AddValue("threads", "", "worker threads per rank; empty: all cores (1 per rank under MPI)");
  cli.AddValue("wcert-table", "",
               "WCERT table (.json from wcert_table); empty: the shipped flight-condition table (with "
               "--paper-maneuver: the paper's, computed for the campaign's grid into DIR)");
  cli.AddValue("maneuvering-tables", "",
               "also guard the helicopters with the maneuvering set (turning, changing speed), its tables in this "
               "directory, computed there first if absent; needs --ranges max_acceleration=A,A");
  cli.AddSwitch("kinematic", "the purely kinematic boundary: WCERT 0 and no inflation");
  cli.AddSwitch("paper-maneuver",
                "fly the paper's maneuver (no drag compensation) with its at-rest table, computed into DIR unless --wcert-table");
  cli.AddSwitch("vertical", "vertical geometry (the helicopter vertical_miss above the quadrotor at the closest "
                            "approach) and the vertical screening");
  cli.AddValue("r-min", "20", "r_min, the separation kept and measured, m (the WCERT table must be for it: the "
                              "shipped ones are for 20 and 152.4, ASTM F3442's NMAC distance)");
  cli.AddSwitch("unmitigated", "also fly every encounter unavoided, for the NMAC and well-clear risk ratios");
  cli.AddSwitch("in-trim", "take every maneuver's start as in trim: no out-of-trim reaction times "
                          "(campaign/data/wcert/out_of_trim)");
  cli.AddSwitch("paper-exit", "end maneuvers by the paper's exit rule (the return unchecked)");
  cli.AddSwitch("disk-inflation", "inflate the guarded sets by a disk offset (the paper's), not by widening r_min");
  cli.AddSwitch("eq6-heading", "fly eq. 6's heading always, unchecked under drag");
  cli.AddValue("ranges", "",
               "overrides of the drawn ranges, \"name=lo,hi;...\": helicopter_speed (10,70 m/s), relative_course "
               "(-180,180 deg), miss_distance (-100,100 m), cpa_time (15,25 s), quad_speed (5,28.3 m/s), latency "
               "(0,2 s), position_sigma (0,5 m), wind_speed (0,10 m/s), max_acceleration (5,15 m/s^2), vertical_miss "
               "(-200,200 m, with --vertical)");
  cli.AddValue("model-file", HELIGUARD_DEFAULT_MODEL_FILE, "the rotorcraft encounter model's parameter file");
  cli.AddValue("replay", "", "rerun encounter I alone with the encounter program's full outputs");
  cli.AddValue("export-daa", "", "with --replay: also write the encounter without avoidance as a DAIDALUS .daa file");
  cli.AddValue("reference", "48.3537,11.7861,450",
               "with --export-daa: where the encounter's origin is, LAT,LON,H (deg, deg, m above the ellipsoid)");
  const int code = ex::RunProgram("campaign", cli, argc, argv, [&world](const ex::CommandLine& c) { return Run(c, world); });
  if (code != 0 && world.size() > 1) world.Abort(code);
  return code;
}
