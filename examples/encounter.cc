// The main job: flies an encounter with the hybrid controller and writes what happened.
//
//   encounter [--scenario FILE.toml] [--wcert S] [--latency S] [--latency-mode propagate|add]
//             [--seed N] [--traffic FILE [--format gdl90|mavlink|opensky] [--reference LAT,LON,H]
//             [--traffic-start S] [--max-gap S]] [--out DIR]
//
// With no arguments it flies the paper's Fig. 6 (DESIGN.md); --scenario flies a file (see
// examples/scenarios/ and safety/include/heliguard/safety/scenario_file.h); the other flags
// override the scenario's values. With recorded traffic (--traffic, or the scenario's
// [traffic] table) the file's aircraft replace the scenario's intruders: each flies its
// recorded track (heliguard::traffic::BuildTracks) and is heard through the scenario's ADS-B
// link model, latency and GPS error included. The NED origin is --reference (latitude deg,
// longitude deg, height m), else the scenario's, else the first report. Writes to DIR (out/encounter):
// trajectory.csv, telemetry.csv (commanded attitude and thrust), events.csv (mode changes),
// log.txt, summary.json, paths.png (horizontal paths with the guarded set at activation) and
// history.png (X, Y, Z, roll, pitch, U1 against time, like the paper's Fig. 6b).
#include <heliguard/dynamics/intruder.h>
#include <heliguard/safety/scenario.h>
#include <heliguard/safety/scenario_file.h>
#include <heliguard/safety/wcert_table.h>
#include <heliguard/traffic/traffic_log.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>

#include "support/cli.h"
#include "support/output.h"

namespace {

namespace hs = heliguard::safety;
namespace hd = heliguard::dynamics;
namespace ht = heliguard::traffic;
namespace ex = heliguard::examples;
constexpr double kDeg = 180.0 / std::numbers::pi;

void WriteOutputs(ex::OutputDir& out, const hs::Scenario& sc, const hs::EncounterResult& r,
                  const hs::HybridController& hc) {
  const auto& sim = hc.simulator();
  const auto& tr = sim.trajectory();
  const std::vector<hs::IntruderTruth> truth = sc.Intruders();

  // The plot shows the mission with a margin, and the intruders within 1 km of the quadrotor.
  Eigen::Vector2d lo = sc.start_ned.head<2>().cwiseMin(sc.waypoint_ned.head<2>()).array() - 150.0;
  Eigen::Vector2d hi = sc.start_ned.head<2>().cwiseMax(sc.waypoint_ned.head<2>()).array() + 150.0;
  std::ofstream& csv = out.Open("trajectory.csv");
  csv << "t_s,mode,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_mps,vy_mps,vz_mps";
  for (std::size_t i = 0; i < truth.size(); ++i) csv << ",heli" << i + 1 << "_x_m,heli" << i + 1 << "_y_m";
  csv << '\n';
  for (std::size_t p = 0; p < tr.size(); ++p) {
    const bool jump = tr.kind(p) != heliguard::automaton::PointKind::kStep;
    if (!jump && p % 20 != 0) continue;  // 50 Hz, plus every jump
    const auto x = tr.state(p);
    csv << tr.time(p) << ',' << sim.automaton().mode(tr.mode(p)).name();
    for (int k = 0; k < 9; ++k) csv << ',' << x[k];
    for (const auto& h : truth) {
      if (!h.motion->Covers(tr.time(p))) {  // a recorded aircraft not known then: empty fields
        csv << ",,";
        continue;
      }
      const Eigen::Vector3d q = h.motion->StateAt(tr.time(p)).position_ned;
      csv << ',' << q.x() << ',' << q.y();
      if ((q - x.head<3>()).head<2>().norm() < 1000.0) {  // far traffic would only shrink the picture
        lo = lo.cwiseMin(q.head<2>());
        hi = hi.cwiseMax(q.head<2>());
      }
    }
    csv << '\n';
  }
  std::ofstream& tel = out.Open("telemetry.csv");
  tel << "t_s,mode,roll_cmd_rad,pitch_cmd_rad,yaw_cmd_rad,u1_n\n";
  for (const auto& s : hc.telemetry()) {
    tel << s.time << ',' << sim.automaton().mode(s.mode).name() << ',' << s.attitude_command.x() << ','
        << s.attitude_command.y() << ',' << s.attitude_command.z() << ',' << s.thrust << '\n';
  }
  sim.WriteEventsCsv(out.Open("events.csv"));
  std::ofstream& log = out.Open("log.txt");
  for (const auto& l : hc.log()) log << l.time << " s: " << l.text << '\n';
  std::ofstream& sets = out.Open("guarded_sets.csv");
  sets << "activation,x_m,y_m\n";
  for (std::size_t a = 0; a < hc.activations().size(); ++a) {
    const auto& ring = hc.activations()[a].guarded_set;
    for (const auto& p : ring) sets << a << ',' << p.x() << ',' << p.y() << '\n';
    if (!ring.empty()) sets << a << ',' << ring.front().x() << ',' << ring.front().y() << "\n\n\n";
  }
  std::ofstream& js = out.Open("summary.json");
  auto number = [](double v) { return std::isfinite(v) ? std::to_string(v) : std::string("null"); };
  js << "{\n  \"scenario\": \"" << ex::JsonEscape(sc.name) << "\",\n  \"min_separation_m\": " << number(r.min_separation)
     << ",\n  \"min_separation_time_s\": " << r.min_separation_time << ",\n  \"min_separation_3d_m\": "
     << number(r.min_separation_3d) << ",\n  \"activations\": [";
  for (std::size_t a = 0; a < r.activations.size(); ++a) {
    js << (a ? ", " : "") << "{\"t_on_s\": " << r.activations[a].on << ", \"t_off_s\": ";
    if (r.activations[a].off >= 0) js << r.activations[a].off; else js << "null";
    js << "}";
  }
  js << "],\n  \"flight_time_s\": " << r.flight_time << ",\n  \"baseline_flight_time_s\": " << r.baseline_flight_time
     << ",\n  \"separation_violated\": " << (r.separation_violated ? "true" : "false")
     << ",\n  \"r_min_m\": " << sc.hybrid.safety.min_separation << ",\n  \"wcert_s\": " << sc.hybrid.safety.reaction_time
     << ",\n  \"effective_reaction_time_s\": " << sc.hybrid.safety.EffectiveReactionTime()
     << ",\n  \"adsb_latency_s\": " << sc.link.latency << ",\n  \"reports_delivered\": " << r.reports_delivered
     << "\n}\n";
  out.Commit();

  std::ofstream& gp = out.Open("plots.gp");
  gp << "set datafile separator ','\nset terminal pngcairo size 1000,900\n"
     << "set output '" << out.External("paths.png").string() << "'\n"
     << "set size ratio -1\nset key top left\nset xlabel 'east Y (m)'\nset ylabel 'north X (m)'\n"
     << "set xrange [" << lo.y() << ":" << hi.y() << "]\nset yrange [" << lo.x() << ":" << hi.x() << "]\n"
     << "set title 'Horizontal paths (" << ex::GnuplotEscape(sc.name) << "), guarded set at activation' noenhanced\n"
     << "plot '" << out.Final("guarded_sets.csv").string() << "' skip 1 u 3:2 w l lc rgb '#1f77b4' t 'guarded set at activation', \\\n"
     << "     '" << out.Final("trajectory.csv").string() << "' skip 1 u 4:3 w l lw 2 lc rgb 'black' t 'quadrotor'";
  const char* colours[] = {"#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2"};
  for (std::size_t i = 0; i < truth.size(); ++i) {
    gp << ", \\\n     '' skip 1 u " << 13 + 2 * i << ":" << 12 + 2 * i << " w l lw 2 dt 2 lc rgb '" << colours[i % 6] << "' t '"
       << ex::GnuplotEscape(truth[i].callsign.empty() ? "helicopter " + std::to_string(i + 1) : truth[i].callsign)
       << "' noenhanced";
  }
  gp << "\nunset xrange\nunset yrange\nset output '" << out.External("history.png").string() << "'\n"
     << "set terminal pngcairo size 1200,1000\nset size noratio\nunset title\nset multiplot layout 3,2\nset key top left\n"
     << "set xlabel 't (s)'\n"
     << "set ylabel 'X (m)'\nplot '" << out.Final("trajectory.csv").string() << "' skip 1 u 1:3 w l lc rgb 'black' t 'X', "
     << sc.waypoint_ned.x() << " w l dt 2 lc rgb 'red' t 'X_d'\n"
     << "set ylabel 'Y (m)'\nplot '' skip 1 u 1:4 w l lc rgb 'black' t 'Y', " << sc.waypoint_ned.y() << " w l dt 2 lc rgb 'red' t 'Y_d'\n"
     << "set ylabel 'altitude -Z (m)'\nplot '' skip 1 u 1:(-$5) w l lc rgb 'black' t '-Z', " << -sc.waypoint_ned.z()
     << " w l dt 2 lc rgb 'red' t '-Z_d'\n"
     << "set ylabel 'roll (deg)'\nplot '" << out.Final("telemetry.csv").string() << "' skip 1 u 1:($3*" << kDeg
     << ") w l dt 2 lc rgb 'blue' t 'commanded', '" << out.Final("trajectory.csv").string() << "' skip 1 u 1:($6*" << kDeg
     << ") w l lc rgb 'black' t 'actual'\n"
     << "set ylabel 'pitch (deg)'\nplot '" << out.Final("telemetry.csv").string() << "' skip 1 u 1:($4*" << kDeg
     << ") w l dt 2 lc rgb 'blue' t 'commanded', '" << out.Final("trajectory.csv").string() << "' skip 1 u 1:($7*" << kDeg
     << ") w l lc rgb 'black' t 'actual'\n"
     << "set ylabel 'U1 (N)'\nplot '" << out.Final("telemetry.csv").string() << "' skip 1 u 1:6 w l lc rgb 'black' t 'U1'\n"
     << "unset multiplot\n";
  gp.flush();
  ex::RunGnuplot(out.Pending("plots.gp"));
  out.Commit();
}

// Reads the scenario's recorded traffic (after the command line's overrides) into its
// recorded intruders, which replace the constant-velocity ones. Returns what it found, for
// the console.
std::string LoadTraffic(hs::Scenario& sc) {
  const hs::TrafficSource& src = sc.traffic;
  ht::Format format;
  if (!src.format.empty()) {
    format = ht::ParseFormat(src.format);
  } else if (const auto guessed = ht::FormatFromPath(src.file)) {
    format = *guessed;
  } else {
    throw ex::UsageError("cannot tell the format of " + src.file +
                         " from its name (.gdl90, .tlog or .csv): give --format gdl90|mavlink|opensky");
  }
  const ht::TrafficLog log = ht::ReadTrafficFile(src.file, format);
  std::optional<ht::Geodetic> reference;
  std::string reference_source = "given";
  if (src.reference) {
    reference = ht::Geodetic{src.reference->x(), src.reference->y(), src.reference->z()};
  } else {
    reference = ht::FirstPosition(log.records);
    reference_source = "the first report";
  }
  if (!reference) {
    throw std::invalid_argument(src.file + ": no report with a time and an altitude to take the reference point from");
  }
  const ht::LocalNed frame(*reference);
  const ht::TrackSet set = ht::BuildTracks(log.records, frame, {src.max_gap, src.start_time});
  if (set.aircraft.empty()) {
    throw std::invalid_argument(src.file + ": no aircraft with at least two usable reports (" +
                                std::to_string(log.records.size()) + " position reports decoded)");
  }
  sc.name += ", traffic from " + std::filesystem::path(src.file).filename().string();
  sc.intruders.clear();
  sc.recorded_intruders.clear();
  long clashes = 0;
  for (const ht::AircraftTrack& a : set.aircraft) {
    // The safety controller keys tracks by the 24 bits: a self-assigned address that equals
    // an ICAO one (sorted first) cannot be told apart and is left out.
    const bool taken = std::any_of(sc.recorded_intruders.begin(), sc.recorded_intruders.end(),
                                   [&a](const hs::RecordedIntruderSpec& r) { return r.address == a.address; });
    if (taken) {
      ++clashes;
      continue;
    }
    sc.recorded_intruders.push_back({a.callsign.substr(0, 8), a.address,
                                     std::make_shared<const hd::RecordedTrack>(a.track)});
  }
  char line[512];
  std::string text;
  std::snprintf(line, sizeof line, "  traffic %s (%s): %ld bytes, %ld messages decoded, %ld skipped", src.file.c_str(),
                ht::FormatName(format), log.bytes, log.decoded, log.skipped.total());
  text += line;
  for (int r = 0; r < static_cast<int>(ht::SkipReason::kCount); ++r) {
    const auto reason = static_cast<ht::SkipReason>(r);
    if (log.skipped[reason] == 0) continue;
    std::snprintf(line, sizeof line, " %s %ld", ht::SkipReasonName(reason), log.skipped[reason]);
    text += line;
  }
  std::snprintf(line, sizeof line,
                "\n  reference %.6f, %.6f, %.1f m (%s); file time %.3f s is t = 0; %ld reports in %zu track(s)"
                " (left out: ownship %ld, no time %ld, no altitude %ld, duplicates %ld, short tracks %ld;"
                " reordered %ld)\n",
                reference->latitude_deg, reference->longitude_deg, reference->height_m, reference_source.c_str(),
                set.start_time, set.used, set.aircraft.size(), set.ownship, set.no_time, set.no_altitude,
                set.duplicates, set.short_tracks, set.reordered);
  text += line;
  for (const ht::AircraftTrack& a : set.aircraft) {
    std::snprintf(line, sizeof line, "    %06X%s %-8s t = %.1f .. %.1f s, %zu reports\n", a.address,
                  a.self_assigned ? " (self-assigned)" : "", a.callsign.c_str(), a.track.start_time(), a.track.end_time(),
                  a.track.samples().size());
    text += line;
  }
  if (clashes > 0) {
    std::snprintf(line, sizeof line, "    %ld self-assigned address(es) equal to an ICAO one left out\n", clashes);
    text += line;
  }
  return text;
}

int Run(const ex::CommandLine& cli) {
  hs::Scenario sc = cli.String("scenario").empty() ? hs::Fig6Scenario() : hs::LoadScenario(cli.String("scenario"));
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
  // Before the WCERT table: the recorded aircraft set the worst closing speed it is read at.
  if (!sc.traffic.file.empty()) traffic = LoadTraffic(sc);
  if (!cli.String("wcert-table").empty()) sc.wcert_table = cli.String("wcert-table");
  std::string wcert_source = "scenario";
  if (!sc.wcert_table.empty()) {
    const hs::WcertTable table = hs::WcertTable::Read(sc.wcert_table);
    const double v = sc.WorstClosingSpeed();
    try {
      sc.hybrid.safety.reaction_time = table.Lookup(sc.hybrid.safety.max_acceleration, v);
    } catch (const std::out_of_range& e) {
      throw std::invalid_argument(sc.wcert_table + ": " + e.what());
    }
    char text[256];
    std::snprintf(text, sizeof text, "table %s (%s) at a_max %.1f m/s^2, v %.1f m/s", sc.wcert_table.c_str(),
                  hs::ConfigurationName(table.configuration), sc.hybrid.safety.max_acceleration, v);
    wcert_source = text;
  }
  if (!cli.String("wcert").empty()) {
    sc.hybrid.safety.reaction_time = cli.Number("wcert", 0.0, 100.0);
    wcert_source = "--wcert";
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
  // In "add" mode the reaction time must cover the latency actually flown.
  if (sc.hybrid.safety.track.latency_mode == hs::LatencyMode::kAddToReactionTime) {
    sc.hybrid.safety.max_latency = std::max(sc.hybrid.safety.max_latency, sc.link.latency);
  }
  if (!cli.String("seed").empty()) {
    const int seed = cli.Integer("seed", 0, 1 << 30);
    sc.link.seed = static_cast<std::uint64_t>(seed) * 2 + 7;
    sc.hybrid.seed = static_cast<std::uint64_t>(seed) * 2 + 1;
  }
  sc.Validate();

  std::unique_ptr<hs::HybridController> hc;
  const hs::EncounterResult r = hs::RunScenario(sc, hc);
  ex::OutputDir out(cli.String("out"));
  WriteOutputs(out, sc, r, *hc);

  std::printf("heliguard encounter: %s\n", sc.name.c_str());
  std::printf("  WCERT from %s\n", wcert_source.c_str());
  std::printf("%s", traffic.c_str());
  std::printf("  a_max %.1f m/s^2, r_min %.0f m, WCERT %.2f s, ADS-B latency %.1f s (%s), GPS error %.0f m\n",
              sc.hybrid.safety.max_acceleration, sc.hybrid.safety.min_separation, sc.hybrid.safety.reaction_time,
              sc.link.latency,
              sc.hybrid.safety.track.latency_mode == hs::LatencyMode::kAddToReactionTime ? "added to the reaction time"
                                                                                         : "reports propagated by age",
              sc.hybrid.gps_sigma);
  for (const auto& a : r.activations) {
    if (a.off >= 0.0) {
      std::printf("  safety mode from t = %.2f s to %.2f s (%.2f s)\n", a.on, a.off, a.off - a.on);
    } else {
      std::printf("  safety mode from t = %.2f s, still on at the end\n", a.on);
    }
  }
  if (std::isfinite(r.min_separation)) {
    std::printf("  minimum horizontal separation %.1f m at t = %.2f s: %s\n", r.min_separation, r.min_separation_time,
                r.separation_violated ? "VIOLATED (below r_min)" : "kept");
  } else {
    std::printf("  no intruder was in the air during the %.0f s flown\n", sc.duration);
  }
  auto arrival = [](double t) {
    char text[32];
    if (t < 0.0) return std::string("no arrival");
    std::snprintf(text, sizeof text, "%.1f s", t);
    return std::string(text);
  };
  std::printf("  flight time %s, %s without the helicopter\n", arrival(r.flight_time).c_str(),
              arrival(r.baseline_flight_time).c_str());
  if (r.separation_violated && sc.recorded_intruders.empty()) {
    std::printf("  note: this 6-DOF model with the paper's drag needs a larger WCERT than the paper's 0.1 s\n"
                "        for this encounter (try --wcert 0.6); see README, 'The paper's encounters'.\n");
  }
  std::printf("  outputs in %s\n", cli.String("out").c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  ex::CommandLine cli("encounter");
  cli.AddValue("scenario", "", "scenario file (TOML); empty: the paper's Fig. 6");
  cli.AddValue("wcert", "", "reaction time (WCERT), s; empty: the scenario's (Fig. 6: the paper's 0.1 s)");
  cli.AddValue("wcert-table", "", "WCERT table (.json from wcert_table), looked up at a_max and the worst closing speed");
  cli.AddValue("latency", "", "ADS-B latency, s; empty: the scenario's");
  cli.AddValue("latency-mode", "", "propagate (filter reports by age) or add (add the latency to WCERT)");
  cli.AddValue("seed", "", "noise seed; empty: the scenario's");
  cli.AddValue("traffic", "", "recorded traffic to fly against (GDL90 capture, MAVLink .tlog or OpenSky CSV)");
  cli.AddValue("format", "", "gdl90, mavlink or opensky; empty: from the file name");
  cli.AddValue("reference", "", "NED origin LAT,LON,H (deg, deg, m); empty: the scenario's, else the first report");
  cli.AddValue("traffic-start", "", "file time (s) that becomes t = 0; empty: the earliest report");
  cli.AddValue("max-gap", "", "s without reports that breaks a recorded track; empty: the scenario's (30 s)");
  cli.AddValue("out", "out/encounter", "output directory");
  return ex::RunProgram("encounter", cli, argc, argv, Run);
}
