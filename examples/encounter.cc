// The main job: flies an encounter with the hybrid controller and writes what happened.
//
//   encounter [--paper] [--scenario FILE.toml] [--wcert S | --wcert-table FILE.json] [--wind-bound M/S]
//             [--latency S] [--latency-mode propagate|add] [--seed N]
//             [--traffic FILE [--format gdl90|mavlink|opensky|daa] [--reference LAT,LON,H]
//             [--traffic-start S] [--max-gap S]] [--out DIR]
//
// With no arguments it flies the paper's Fig. 6 mission, wind and helicopter with heliguard's
// configuration (hsim::HeliguardScenario(): the drag-compensating maneuver, reaction times from
// the shipped flight-condition table, the envelope protection, the vertical screening), then
// prints one line of the same encounter flown with the paper's configuration. --paper starts
// from the paper's configuration instead (with no scenario: Fig. 6 exactly as published,
// hsim::Fig6Scenario()); --scenario flies a file, its keys over that start (see
// examples/scenarios/ and sim/include/heliguard/sim/scenario_file.h); the other flags
// override the scenario's values. With recorded traffic (--traffic, or the scenario's
// [traffic] table) the file's aircraft replace the scenario's intruders: each flies its
// recorded track (heliguard::traffic::BuildTracks) and is heard through the scenario's ADS-B
// link model, latency and GPS error included. The NED origin is --reference (latitude deg,
// longitude deg, height m), else the scenario's, else the ownship's first report (a .daa file's
// first aircraft, a GDL90 Ownship Report), else the first traffic report. Writes to DIR (out/encounter):
// trajectory.csv, telemetry.csv (commanded attitude and thrust), events.csv (mode changes),
// log.txt, summary.json, paths.png (horizontal paths with the guarded set at activation) and
// history.png (X, Y, Z, roll, pitch, U1 against time, like the paper's Fig. 6b).
#include <heliguard/dynamics/intruder.h>
#include <heliguard/safety/wcert_table.h>
#include <heliguard/sim/encounter_runner.h>
#include <heliguard/sim/scenario.h>
#include <heliguard/sim/scenario_file.h>
#include <heliguard/traffic/traffic_log.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>

#include "support/cli.h"
#include "support/encounter_outputs.h"
#include "support/output.h"
#include "support/traffic_format.h"
#include "support/traffic_replay.h"

namespace {

namespace hs = heliguard::safety;
namespace hd = heliguard::dynamics;
namespace ht = heliguard::traffic;
namespace ex = heliguard::examples;
namespace hsim = heliguard::sim;

// A flight time as text: "12.3 s", or "no arrival" for a negative one.
std::string Seconds(double t) {
  if (t < 0.0) return "no arrival";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", t);
  return text;
}

int Run(const ex::CommandLine& cli) {
  // Heliguard's configuration by default; the paper's with --paper (Fig. 6 exactly as published).
  const bool paper = cli.Switch("paper");
  const hsim::Scenario base =
      paper ? hsim::Fig6Scenario()
            : hsim::HeliguardScenario(HELIGUARD_DEFAULT_WCERT_TABLE, hs::WcertTableFiles(HELIGUARD_WIDENED_WCERT_DIR),
                                      hs::WcertTableFiles(HELIGUARD_OUT_OF_TRIM_WCERT_DIR));
  hsim::Scenario sc = cli.String("scenario").empty() ? base : hsim::LoadScenario(cli.String("scenario"), base);
  const bool demo = cli.String("scenario").empty() && cli.String("traffic").empty() && !paper;
  if (!cli.String("traffic").empty()) {
    // Another file: the scenario's format and start time were its file's; its reference
    // point is its mission's origin and stays.
    sc.traffic.file = cli.String("traffic");
    sc.traffic.format.clear();
    sc.traffic.start_time.reset();
  }
  for (const char* flag : {"format", "reference", "traffic-start", "max-gap"}) {
    if (!cli.String(flag).empty() && sc.traffic.file.empty()) {
      throw ex::UsageError(std::string("--") + flag + " needs --traffic (or a scenario with a [traffic] file)");
    }
  }
  if (!cli.String("format").empty()) {
    sc.traffic.format = cli.String("format");
    (void)ht::ParseFormat(sc.traffic.format);  // a clear error now, before anything is read
  }
  if (!cli.String("reference").empty()) {
    const std::vector<double> ref = cli.Numbers("reference", 3);
    try {
      ht::ValidateGeodetic({ref[0], ref[1], ref[2]}, "--reference");
    } catch (const std::invalid_argument& e) {
      throw ex::UsageError(e.what());
    }
    sc.traffic.reference = Eigen::Vector3d(ref[0], ref[1], ref[2]);
  }
  if (!cli.String("traffic-start").empty()) sc.traffic.start_time = cli.Number("traffic-start", 0.0, 1e11);
  if (!cli.String("max-gap").empty()) sc.traffic.max_gap = cli.Number("max-gap", 0.0, 3600.0, true);
  std::string traffic;
  if (!sc.traffic.file.empty()) traffic = ex::LoadTraffic(sc);
  if (!cli.String("wcert-table").empty() && !cli.String("wcert").empty()) {
    throw ex::UsageError("--wcert and --wcert-table exclude each other");
  }
  if (!cli.String("wcert-table").empty()) {
    sc.wcert_table = cli.String("wcert-table");
    sc.widened_wcert_tables.clear();  // those were for the scenario's table
    sc.out_of_trim_tables.clear();
  }
  if (!cli.String("wcert").empty()) {
    sc.hybrid.safety.reaction_time = cli.Number("wcert", 0.0, 100.0);
    sc.wcert_table.clear();  // a fixed reaction time instead of the scenario's table
    sc.widened_wcert_tables.clear();
    sc.out_of_trim_tables.clear();
  }
  if (!cli.String("wind-bound").empty()) sc.wind_bound = cli.Number("wind-bound", 0.0, 1e3);
  std::string wcert_source = !cli.String("wcert").empty() ? "--wcert" : "scenario";
  if (!sc.wcert_table.empty()) {
    // Read now, for a clear error before anything flies; the run reads it again.
    hsim::Scenario checked = sc;
    checked.hybrid.safety.wind_bound = sc.wind_bound.value_or(sc.wind_ned.head<2>().norm());
    const std::shared_ptr<const hs::WcertTable> table = hsim::ApplyWcertTable(checked);
    char text[512];
    std::snprintf(text, sizeof text,
                  "table %s (%s), per guarded set at its relative speed and the air-speed bound (ground speed + "
                  "%.1f m/s of wind)",
                  sc.wcert_table.c_str(), hs::ConfigurationName(table->configuration),
                  checked.hybrid.safety.wind_bound);
    wcert_source = text;
  }
  if (!cli.String("latency").empty()) sc.link.latency = cli.Number("latency", 0.0, 100.0);
  const std::string mode = cli.String("latency-mode");
  if (mode == "add") {
    sc.hybrid.safety.track.latency_mode = hs::LatencyMode::kAddToReactionTime;
  } else if (mode == "propagate") {
    sc.hybrid.safety.track.latency_mode = hs::LatencyMode::kPropagateByAge;
  } else if (!mode.empty()) {
    throw ex::UsageError("--latency-mode = '" + mode + "' is out of range: must be propagate or add");
  }
  if (!cli.String("max-latency").empty()) sc.hybrid.safety.max_latency = cli.Number("max-latency", 0.0, 100.0);
  // In "add" mode only max_latency is added to the reaction time: it must cover the link's.
  if (sc.hybrid.safety.track.latency_mode == hs::LatencyMode::kAddToReactionTime &&
      sc.link.latency > sc.hybrid.safety.max_latency) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "ADS-B latency %.3g s (--latency or adsb.latency_s) is above the %.3g s added to the reaction time "
                  "(--max-latency or safety.max_latency_s) with --latency-mode add",
                  sc.link.latency, sc.hybrid.safety.max_latency);
    throw ex::UsageError(text);
  }
  if (!cli.String("seed").empty()) {
    const int seed = cli.Integer("seed", 0, 1 << 30);
    sc.link.seed = static_cast<std::uint64_t>(seed) * 2 + 7;
    sc.hybrid.seed = static_cast<std::uint64_t>(seed) * 2 + 1;
  }
  sc.Validate();

  ex::OutputDir out(cli.String("out"));
  ex::EncounterWriter writer(out, sc);
  std::unique_ptr<hsim::HybridController> hc;
  const hsim::EncounterResult r = hsim::RunEncounter(sc, {}, &writer, &hc);
  const double cruise = sc.hybrid.control.position.cruise_speed, flown = hc->params().control.position.cruise_speed;
  std::optional<double> uncapped;
  if (flown < cruise) {
    // What the cap costs: the same delivery alone, uncapped.
    hsim::Scenario alone = sc;
    alone.intruders.clear();
    alone.recorded_intruders.clear();
    alone.hybrid.safety.envelope_protection = false;
    uncapped = hsim::RunEncounter(alone, {.baseline = hsim::Baseline::kNone}).flight_time;
  }
  writer.Finish(r, *hc, uncapped);

  std::printf("heliguard encounter: %s\n", sc.name.c_str());
  std::printf("  WCERT from %s\n", wcert_source.c_str());
  std::printf("%s", traffic.c_str());
  char latency[128];
  if (sc.hybrid.safety.track.latency_mode == hs::LatencyMode::kAddToReactionTime) {
    if (sc.wcert_table.empty()) {
      std::snprintf(latency, sizeof latency, "%.1f s added to the reaction time: sets lifted for %.2f s",
                    sc.hybrid.safety.max_latency, sc.hybrid.safety.EffectiveReactionTime());
    } else {
      std::snprintf(latency, sizeof latency, "%.1f s added to each set's reaction time", sc.hybrid.safety.max_latency);
    }
  } else {
    std::snprintf(latency, sizeof latency, "reports propagated by age");
  }
  char wcert[64];
  if (sc.wcert_table.empty()) {
    std::snprintf(wcert, sizeof wcert, "WCERT %.2f s", sc.hybrid.safety.reaction_time);
  } else {
    double largest = 0.0;
    for (const hsim::ActivationRecord& a : hc->activations()) largest = std::max(largest, a.reaction_time);
    if (hc->activations().empty()) {
      std::snprintf(wcert, sizeof wcert, "WCERT per set");
    } else {
      std::snprintf(wcert, sizeof wcert, "WCERT per set (%.2f s at activation)", largest);
    }
  }
  std::printf("  a_max %.1f m/s^2, r_min %.0f m, %s, ADS-B latency %.1f s (%s), GPS error %.0f m\n",
              sc.hybrid.safety.max_acceleration, sc.hybrid.safety.min_separation, wcert, sc.link.latency, latency,
              sc.hybrid.gps_sigma);
  if (r.reports_rejected > 0 || r.track_restarts > 0 || r.velocity_flags > 0) {
    std::printf("  %ld report(s) rejected as inconsistent with their track, %ld track restart(s), %ld velocity "
                "flag(s) (see log.txt)\n", r.reports_rejected, r.track_restarts, r.velocity_flags);
  }
  if (uncapped) {
    const hs::SafetyParams& flown_safety = hc->params().safety;
    std::printf("  envelope protection: cruise %.1f m/s (capped from %.1f) keeps cruise plus %.1f m/s of wind within "
                "the table's %.1f m/s of air speed; alone, the delivery takes %s, %s uncapped\n",
                flown, cruise, flown_safety.wind_bound, flown_safety.wcert_table->grid.s_max,
                Seconds(r.baseline_flight_time).c_str(), Seconds(*uncapped).c_str());
  }
  if (r.outside_envelope > 0) {
    std::printf("  %ld guarded set(s) built outside the WCERT table's grid, by the out-of-grid policy (see log.txt)\n",
                r.outside_envelope);
  }
  for (const auto& a : r.activations) {
    if (a.off >= 0.0) {
      std::printf("  safety mode from t = %.2f s to %.2f s (%.2f s)\n", a.on, a.off, a.off - a.on);
    } else {
      std::printf("  safety mode from t = %.2f s, still on at the end\n", a.on);
    }
  }
  if (std::isfinite(r.min_separation)) {
    std::printf("  minimum horizontal separation %.1f m at t = %.2f s: %s (3-D: %.1f m)\n", r.min_separation,
                r.min_separation_time, r.separation_violated ? "VIOLATED (below r_min)" : "kept", r.min_separation_3d);
  } else {
    std::printf("  no intruder was in the air during the %.0f s flown\n", sc.duration);
  }
  std::printf("  flight time %s, %s without the helicopter\n", Seconds(r.flight_time).c_str(),
              Seconds(r.baseline_flight_time).c_str());
  if (r.separation_violated && sc.wcert_table.empty()) {
    std::printf("  note: a WCERT of %.2f s is too short for this 6-DOF model in this encounter: give a larger\n"
                "        --wcert, or --wcert-table with a table for this vehicle (docs/encounters.md).\n",
                sc.hybrid.safety.reaction_time);
  }
  std::printf("  outputs in %s\n", cli.String("out").c_str());
  if (demo) {
    // The same encounter as the paper flies it (encounter --paper), for comparison.
    const hsim::EncounterResult p = hsim::RunEncounter(hsim::Fig6Scenario(), {.baseline = hsim::Baseline::kNone});
    std::printf("  the paper's configuration on Fig. 6 (its maneuver, WCERT 0.1 s, horizontal only; encounter --paper): "
                "minimum separation %.1f m, %s\n",
                p.min_separation, p.separation_violated ? "below r_min" : "kept");
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("encounter");
  cli.AddValue("scenario", "", "scenario file (TOML); keys left out keep the default's; empty: the Fig. 6 mission");
  cli.AddSwitch("paper", "the paper's configuration (its maneuver, WCERT 0.1 s, horizontal only) instead of heliguard's: "
                         "with no scenario, Fig. 6 as published");
  cli.AddValue("wcert", "", "a fixed reaction time (WCERT), s, instead of the table; empty: the scenario's");
  cli.AddValue("wcert-table", "", "WCERT table (.json from wcert_table): each guarded set takes its reaction time from it");
  cli.AddValue("wind-bound", "", "the wind speed the safety logic assumes at most, m/s; empty: the scenario's wind");
  cli.AddValue("latency", "", "ADS-B latency, s; empty: the scenario's");
  cli.AddValue("latency-mode", "", "propagate (filter reports by age) or add (add the latency to WCERT)");
  cli.AddValue("max-latency", "", "s added to the reaction time with --latency-mode add; empty: the scenario's");
  cli.AddValue("seed", "", "noise seed; empty: the scenario's");
  cli.AddValue("traffic", "", "recorded traffic to fly against (GDL90 capture, MAVLink .tlog or OpenSky CSV)");
  cli.AddValue("format", "", "gdl90, mavlink, opensky or daa; empty: from the file name, else its first bytes");
  cli.AddValue("reference", "", "NED origin LAT,LON,H (deg, deg, m); empty: the scenario's, else the ownship's first report, else the first report");
  cli.AddValue("traffic-start", "", "file time (s) that becomes t = 0; empty: the scenario's, else the earliest report");
  cli.AddValue("max-gap", "", "s without reports that breaks a recorded track; empty: the scenario's (30 s)");
  cli.AddValue("out", "out/encounter", "output directory");
  return ex::RunProgram("encounter", cli, argc, argv, Run);
}
