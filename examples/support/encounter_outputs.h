// The files an encounter run writes (the encounter program's, and campaign --replay's), by an
// observer of the run: trajectory.csv, telemetry.csv, events.csv, log.txt, guarded_sets.csv,
// summary.json, paths.png and history.png (gnuplot, from those CSVs). The trajectory's intruder
// columns carry their callsigns; summary.json gives the separation per intruder and the time in
// each mode.
#pragma once

#include <heliguard/automaton/simulator.h>
#include <heliguard/sim/scenario.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cmath>
#include <numbers>
#include <optional>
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

/// Writes an encounter's files as it flies: give it to sim::RunEncounter as the observer (it
/// streams the trajectory at 50 Hz plus every jump and input, the telemetry, the log and the
/// guarded set of each activation), then call Finish() with the result and the controller
/// RunEncounter kept (the event log, summary.json and the plots). Nothing is published before
/// Finish(): a run that throws leaves no file.
class EncounterWriter : public sim::RunObserver {
 public:
  EncounterWriter(OutputDir& out, const sim::Scenario& sc)
      : out_(out), sc_(sc), truth_(sc.Intruders()),
        lo_(sc.start_ned.head<2>().cwiseMin(sc.waypoint_ned.head<2>()).array() - 150.0),
        hi_(sc.start_ned.head<2>().cwiseMax(sc.waypoint_ned.head<2>()).array() + 150.0),
        trajectory_(out.Open("trajectory.csv")), telemetry_(out.Open("telemetry.csv")), log_(out.Open("log.txt")),
        sets_(out.Open("guarded_sets.csv")) {
    trajectory_ << "t_s,mode,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,vx_mps,vy_mps,vz_mps";
    for (const std::string& name : IntruderColumnNames(truth_)) trajectory_ << ',' << name << "_x_m," << name << "_y_m";
    trajectory_ << '\n';
    telemetry_ << "t_s,mode,roll_cmd_rad,pitch_cmd_rad,yaw_cmd_rad,u1_n\n";
    sets_ << "activation,x_m,y_m\n";
  }

  void OnStart(const automaton::Simulator& simulator) override {
    modes_.clear();
    for (automaton::ModeId m = 0; m < simulator.automaton().mode_count(); ++m) {
      modes_.emplace_back(simulator.automaton().mode(m).name());
    }
  }

  // The plot shows the mission with a margin, and the intruders within 1 km of the quadrotor.
  void OnPoint(double t, automaton::ModeId mode, automaton::PointKind kind, const automaton::Vector& x) override {
    const bool jump = kind != automaton::PointKind::kStep;
    if (!jump && points_++ % 20 != 0) return;  // 50 Hz, plus every jump and input
    if (jump) ++points_;
    trajectory_ << t << ',' << modes_[mode];
    for (int k = 0; k < 9; ++k) trajectory_ << ',' << x[k];
    for (const sim::IntruderTruth& h : truth_) {
      if (!h.motion->Covers(t)) {  // a recorded aircraft not known then: empty fields
        trajectory_ << ",,";
        continue;
      }
      const Eigen::Vector3d q = h.motion->StateAt(t).position_ned;
      trajectory_ << ',' << q.x() << ',' << q.y();
      if ((q - x.head<3>()).head<2>().norm() < 1000.0) {  // far traffic would only shrink the picture
        lo_ = lo_.cwiseMin(q.head<2>());
        hi_ = hi_.cwiseMax(q.head<2>());
      }
    }
    trajectory_ << '\n';
  }

  void OnTelemetry(const sim::TelemetrySample& s) override {
    telemetry_ << s.time << ',' << modes_[s.mode] << ',' << s.attitude_command.x() << ',' << s.attitude_command.y()
               << ',' << s.attitude_command.z() << ',' << s.thrust << '\n';
  }

  void OnLog(const sim::LogEntry& l) override { log_ << l.time << " s: " << l.text << '\n'; }

  void OnActivation(const sim::ActivationRecord& record) override {
    const std::vector<Eigen::Vector2d>& ring = record.guarded_set;
    for (const Eigen::Vector2d& p : ring) sets_ << activations_ << ',' << p.x() << ',' << p.y() << '\n';
    if (!ring.empty()) sets_ << activations_ << ',' << ring.front().x() << ',' << ring.front().y() << "\n\n\n";
    ++activations_;
  }

  /// The event log, summary.json and the plots; publishes every file.
  /// `uncapped_flight_time`: the mission flown alone without the envelope's cruise cap, s (the
  /// cap's cost), when the cruise was capped.
  void Finish(const sim::EncounterResult& r, const sim::HybridController& hc,
              std::optional<double> uncapped_flight_time = std::nullopt);

 private:
  OutputDir& out_;
  const sim::Scenario& sc_;
  const std::vector<sim::IntruderTruth> truth_;
  Eigen::Vector2d lo_, hi_;
  std::ofstream& trajectory_;
  std::ofstream& telemetry_;
  std::ofstream& log_;
  std::ofstream& sets_;
  std::vector<std::string> modes_;
  std::size_t points_ = 0;       // trajectory points seen
  std::size_t activations_ = 0;  // activations seen
};

inline void EncounterWriter::Finish(const sim::EncounterResult& r, const sim::HybridController& hc,
                                    std::optional<double> uncapped_flight_time) {
  namespace ex = heliguard::examples;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  OutputDir& out = out_;
  const sim::Scenario& sc = sc_;
  const std::vector<sim::IntruderTruth>& truth = truth_;
  const Eigen::Vector2d lo = lo_, hi = hi_;
  hc.simulator().WriteEventsCsv(out.Open("events.csv"));
  auto number = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json activations = nlohmann::ordered_json::array();
  const std::vector<sim::ActivationRecord>& records = hc.activations();
  for (std::size_t k = 0; k < r.activations.size(); ++k) {
    const auto& a = r.activations[k];
    activations.push_back({{"t_on_s", a.on},
                           {"t_off_s", a.off >= 0.0 ? nlohmann::ordered_json(a.off) : nlohmann::ordered_json(nullptr)},
                           {"reaction_time_s", k < records.size() ? nlohmann::ordered_json(records[k].reaction_time)
                                                                  : nlohmann::ordered_json(nullptr)}});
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
      {"cruise_speed_mps", hc.params().control.position.cruise_speed},
      {"cruise_capped", hc.params().control.position.cruise_speed < sc.hybrid.control.position.cruise_speed},
      {"uncapped_baseline_flight_time_s",
       uncapped_flight_time ? nlohmann::ordered_json(*uncapped_flight_time) : nlohmann::ordered_json(nullptr)},
      {"separation_violated", r.separation_violated},
      {"r_min_m", sc.hybrid.safety.min_separation},
      {"wcert_table", sc.wcert_table.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(sc.wcert_table)},
      {"wcert_s", sc.wcert_table.empty() ? nlohmann::ordered_json(sc.hybrid.safety.reaction_time) : nlohmann::ordered_json(nullptr)},
      {"effective_reaction_time_s", sc.wcert_table.empty() ? nlohmann::ordered_json(sc.hybrid.safety.EffectiveReactionTime())
                                                           : nlohmann::ordered_json(nullptr)},
      {"adsb_latency_s", sc.link.latency},
      {"reports_delivered", r.reports_delivered},
      {"reports_rejected", r.reports_rejected},
      {"track_restarts", r.track_restarts},
      {"velocity_flags", r.velocity_flags},
      {"outside_envelope", r.outside_envelope},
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
