// The files an encounter run writes (the encounter program's, and campaign --replay's):
// trajectory.csv, telemetry.csv, events.csv, log.txt, guarded_sets.csv, summary.json,
// paths.png and history.png (gnuplot, from those CSVs). The trajectory's intruder columns carry
// their callsigns; summary.json gives the separation per intruder and the time in each mode.
#pragma once

#include <heliguard/sim/scenario.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "output.h"

namespace heliguard::examples {

/// Column-name stems for the intruders of a trajectory file: each callsign with anything but
/// letters, digits and '_' replaced by '_', its address in hexadecimal when it has none or
/// shares it with an earlier intruder.
inline std::vector<std::string> IntruderColumnNames(const std::vector<sim::IntruderTruth>& truth) {
  std::vector<std::string> names;
  for (const sim::IntruderTruth& h : truth) {
    std::string name;
    for (char c : h.callsign) name += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
    char address[8];
    std::snprintf(address, sizeof address, "%06X", static_cast<unsigned>(h.address));
    if (name.empty()) {
      name = address;
    } else if (std::find(names.begin(), names.end(), name) != names.end()) {
      name += std::string("_") + address;
    }
    names.push_back(name);
  }
  return names;
}

inline void WriteEncounterOutputs(OutputDir& out, const sim::Scenario& sc, const sim::EncounterResult& r,
                                  const sim::HybridController& hc) {
  namespace ex = heliguard::examples;
  namespace hsim = heliguard::sim;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const auto& sim = hc.simulator();
  const auto& tr = sim.trajectory();
  const std::vector<hsim::IntruderTruth> truth = sc.Intruders();

  // The plot shows the mission with a margin, and the intruders within 1 km of the quadrotor.
  Eigen::Vector2d lo = sc.start_ned.head<2>().cwiseMin(sc.waypoint_ned.head<2>()).array() - 150.0;
  Eigen::Vector2d hi = sc.start_ned.head<2>().cwiseMax(sc.waypoint_ned.head<2>()).array() + 150.0;
  std::ofstream& csv = out.Open("trajectory.csv");
  csv << "t_s,mode,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_mps,vy_mps,vz_mps";
  for (const std::string& name : IntruderColumnNames(truth)) csv << ',' << name << "_x_m," << name << "_y_m";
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
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json activations = nlohmann::ordered_json::array();
  for (const auto& a : r.activations) {
    activations.push_back({{"t_on_s", a.on}, {"t_off_s", a.off >= 0.0 ? nlohmann::ordered_json(a.off) : nlohmann::ordered_json(nullptr)}});
  }
  nlohmann::ordered_json per_intruder = nlohmann::ordered_json::array();
  for (const auto& i : r.per_intruder) {
    char address[8];
    std::snprintf(address, sizeof address, "%06X", static_cast<unsigned>(i.address));
    per_intruder.push_back({{"callsign", i.callsign}, {"address", address},
                            {"min_separation_m", number(i.min_separation)},
                            {"min_separation_time_s", std::isfinite(i.min_separation) ? nlohmann::ordered_json(i.min_separation_time)
                                                                                      : nlohmann::ordered_json(nullptr)}});
  }
  const nlohmann::ordered_json summary = {
      {"scenario", sc.name},
      {"min_separation_m", number(r.min_separation)},
      {"min_separation_time_s", r.min_separation_time},
      {"min_separation_3d_m", number(r.min_separation_3d)},
      {"per_intruder", per_intruder},
      {"activations", activations},
      {"time_in_mode_s", r.time_in_mode},
      {"flight_time_s", r.flight_time},
      {"baseline_flight_time_s", r.baseline_flight_time},
      {"separation_violated", r.separation_violated},
      {"r_min_m", sc.hybrid.safety.min_separation},
      {"wcert_s", sc.hybrid.safety.reaction_time},
      {"effective_reaction_time_s", sc.hybrid.safety.EffectiveReactionTime()},
      {"adsb_latency_s", sc.link.latency},
      {"reports_delivered", r.reports_delivered},
  };
  out.Open("summary.json") << summary.dump(2) << '\n';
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

}  // namespace heliguard::examples
