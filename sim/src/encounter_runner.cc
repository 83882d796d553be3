// The encounter runner: builds the controller (with the user's modes), delivers the reports,
// flies, and measures; the baseline; the far-range test; the WCERT table.
#include <heliguard/sim/encounter_runner.h>

#include <heliguard/dynamics/wind.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace heliguard::sim {
namespace {

double DistanceToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + u * ab)).norm();
}

std::unique_ptr<HybridController> Build(const Scenario& sc, const RunOptions& options) {
  HybridParams hp = sc.hybrid;
  hp.record_steps = options.sample_period == 0.0;
  return std::make_unique<HybridController>(hp, sc.waypoint_ned, std::make_shared<dynamics::ConstantWind>(sc.wind_ned),
                                            options.setup);
}

void Measure(EncounterResult& r, double t, const Eigen::Vector3d& p, const std::vector<IntruderTruth>& truth) {
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const IntruderTruth& heli = truth[i];
    if (!heli.motion->Covers(t)) continue;  // a recorded aircraft not in the air then
    const Eigen::Vector3d d = p - heli.motion->StateAt(t).position_ned;
    const double horizontal = d.head<2>().norm();
    if (horizontal < r.min_separation) {
      r.min_separation = horizontal;
      r.min_separation_time = t;
    }
    EncounterResult::IntruderSeparation& own = r.per_intruder[i];
    if (horizontal < own.min_separation) {
      own.min_separation = horizontal;
      own.min_separation_time = t;
    }
    r.min_separation_3d = std::min(r.min_separation_3d, d.norm());
    const double vertical = std::abs(d.z());
    if (horizontal < kNearMidAirCollision.horizontal && vertical < kNearMidAirCollision.vertical) {
      r.near_mid_air_collision = true;
    }
    if (horizontal < kWellClear.horizontal && vertical < kWellClear.vertical) r.well_clear_lost = true;
  }
}

// Whether every intruder's known motion, for the rest of the run, stays farther than `far` from
// the straight line from p to the waypoint (every 0.5 s: an intruder moves at most ~43 m
// between samples, inside FarRange's 200 m).
bool NothingCanComeNear(const Scenario& sc, const std::vector<IntruderTruth>& truth, double t,
                        const Eigen::Vector3d& p, double far) {
  for (const IntruderTruth& h : truth) {
    for (double tau = t; tau <= sc.duration + 0.25; tau += 0.5) {
      const double at = std::min(tau, sc.duration);
      if (!h.motion->Covers(at)) continue;
      if (DistanceToSegment(h.motion->StateAt(at).position_ned.head<2>(), p.head<2>(), sc.waypoint_ned.head<2>()) <=
          far) {
        return false;
      }
    }
  }
  return true;
}

// One flight, recorded or sampled; the arrival and (with intruders) the separation.
void FlyOnce(const Scenario& sc, const RunOptions& options, bool baseline, HybridController& hc,
             EncounterResult& r) {
  hc.Start(StartState(sc));
  const std::vector<IntruderTruth> truth = sc.Intruders();
  r.reports_delivered = options.hear_traffic ? DeliverReports(sc, truth, hc) : 0;
  r.min_separation = r.min_separation_3d = std::numeric_limits<double>::infinity();
  r.per_intruder.clear();
  for (const IntruderTruth& h : truth) r.per_intruder.push_back({h.address, h.callsign});
  const automaton::ModeId safety_mode = hc.simulator().automaton().FindMode("safety");
  if (options.sample_period == 0.0) {
    hc.ReserveUntil(sc.duration);
    hc.AdvanceTo(sc.duration);
    const automaton::Trajectory& tr = hc.simulator().trajectory();
    for (std::size_t i = 0; i < tr.size(); ++i) Measure(r, tr.time(i), tr.state(i).head<3>(), truth);
    r.flight_time = ArrivalTime(tr, sc.waypoint_ned);
  } else {
    const double far = FarRange(sc);
    const long samples = static_cast<long>(std::ceil(sc.duration / options.sample_period));
    const long per_second = std::max(1L, std::lround(1.0 / options.sample_period));
    for (long k = 0; k <= samples; ++k) {
      const double t = std::min(sc.duration, static_cast<double>(k) * options.sample_period);
      hc.AdvanceTo(t);
      const automaton::HybridState& st = hc.simulator().state();
      const Eigen::Vector3d p = st.x.head<3>();
      Measure(r, t, p, truth);
      if (r.flight_time < 0.0 && Arrived(p, st.x.segment<3>(dynamics::kVelocityIndex), sc.waypoint_ned)) {
        r.flight_time = t;
        if (baseline && options.stop_early) break;
      }
      if (!options.stop_early || k % per_second != 0 || st.mode == safety_mode || truth.empty()) continue;
      if (!NothingCanComeNear(sc, truth, t, p, far)) continue;
      if (!r.well_clear_lost && !NothingCanComeNear(sc, truth, t, p, kWellClear.horizontal)) continue;
      // A run that used the safety mode goes on to its arrival (the navigation delay needs it).
      bool activated = false;
      const automaton::EventLog& so_far = hc.simulator().events();
      for (std::size_t i = 0; i < so_far.size() && !activated; ++i) activated = so_far.to(i) == safety_mode;
      if (!activated || r.flight_time >= 0.0) break;
    }
  }
  const automaton::EventLog& ev = hc.simulator().events();
  for (std::size_t e = 0; e < ev.size(); ++e) {
    // A re-target (safety -> safety) closes one activation and opens the next.
    if (ev.from(e) == safety_mode && !r.activations.empty()) r.activations.back().off = ev.time(e);
    if (ev.to(e) == safety_mode) r.activations.push_back({ev.time(e), -1.0});
  }
  r.separation_violated = r.min_separation < sc.hybrid.safety.min_separation;
  r.reports_rejected = hc.run().reports_rejected;
  r.track_restarts = hc.run().track_restarts;
  r.velocity_flags = hc.run().velocity_flags;
  r.outside_envelope = hc.run().safety.outside_envelope_builds();
  const automaton::HybridAutomaton& a = hc.simulator().automaton();
  for (automaton::ModeId m = 0; m < a.mode_count(); ++m) r.time_in_mode[std::string(a.mode(m).name())] = 0.0;
  double since = 0.0;
  for (std::size_t e = 0; e < ev.size(); ++e) {
    r.time_in_mode[std::string(a.mode(ev.from(e)).name())] += ev.time(e) - since;
    since = ev.time(e);
  }
  r.time_in_mode[std::string(a.mode(hc.simulator().state().mode).name())] += hc.simulator().state().time - since;
}

double FlyAlone(const Scenario& sc, const RunOptions& options) {
  Scenario alone = sc;
  alone.intruders.clear();
  alone.recorded_intruders.clear();
  const std::unique_ptr<HybridController> hc = Build(alone, options);
  EncounterResult r;
  FlyOnce(alone, options, true, *hc, r);
  return r.flight_time;
}

}  // namespace

void RunOptions::Validate() const {
  if (!(std::isfinite(sample_period) && sample_period >= 0.0)) {
    throw std::invalid_argument("RunOptions.sample_period = " + std::to_string(sample_period) +
                                " s is out of range: must be finite and >= 0 (0: every step)");
  }
  if (stop_early && sample_period == 0.0) {
    throw std::invalid_argument("RunOptions.stop_early needs sample_period > 0 (a recorded run flies to its end)");
  }
}

std::shared_ptr<const safety::WcertTable> ApplyWcertTable(Scenario& sc) {
  auto table = std::make_shared<const safety::WcertTable>(safety::WcertTable::Read(sc.wcert_table));
  sc.hybrid.safety.wcert_table = table;
  sc.hybrid.safety.widened_wcert_tables = safety::ReadWcertTables(sc.widened_wcert_tables);
  try {
    sc.hybrid.safety.Validate();
  } catch (const std::invalid_argument& e) {
    std::string files = sc.wcert_table;
    for (const std::string& file : sc.widened_wcert_tables) files += ", " + file;
    throw std::invalid_argument(files + ": " + e.what());
  }
  sc.wcert_table.clear();
  sc.widened_wcert_tables.clear();
  return table;
}

double FarRange(const Scenario& sc) {
  const safety::SafetyParams& s = sc.hybrid.safety;
  const double v = sc.WorstClosingSpeed();
  // A table's reaction time at the leg's air speed, or at the table's top air speed if that is
  // more (a maneuver's air speed is the table's to bound).
  double reaction = s.ReactionTimeFor(v, sc.hybrid.control.position.cruise_speed + s.wind_bound).wcert;
  if (s.wcert_table) reaction = std::max(reaction, s.ReactionTimeFor(v, s.wcert_table->grid.s_max).wcert);
  // The set's top (its WCMMD) plus r across bounds every point's range; Extent() is looser
  // (conservative for put-off rebuilds), and a larger range here only flies longer.
  const std::shared_ptr<const reach::AvoidSetModel> avoid = safety::AvoidSetOf(s);
  const double inflation = s.InflationFor(v, s.track.position_sigma);
  const double slack = v * (2.0 * sc.link.latency + 1.0) + 10.0 * sc.link.position_sigma;
  double reach = avoid->Wcmmd(v) + avoid->min_separation() + v * reaction + inflation + slack;
  // A widened set (SafetyParams::widen_separation) reaches farther: K_h's top at r + rho, and
  // the widened table's reaction time, at the same two air speeds.
  const double airspeeds[] = {sc.hybrid.control.position.cruise_speed + s.wind_bound,
                              s.wcert_table ? s.wcert_table->grid.s_max : 0.0};
  for (const double airspeed : airspeeds) {
    if (const std::optional<safety::WcertBound> w = s.WidenedReactionTimeFor(v, airspeed, inflation)) {
      const std::shared_ptr<const reach::AvoidSetModel> widened = avoid->Widened(inflation);
      reach = std::max(reach, widened->Wcmmd(v) + widened->min_separation() + v * w->wcert + slack);
    }
  }
  return 2.0 * reach + 200.0;
}

EncounterResult RunEncounter(const Scenario& scenario, const RunOptions& options, RunObserver* observer,
                             std::unique_ptr<HybridController>* keep) {
  options.Validate();
  scenario.Validate();
  Scenario sc = scenario;
  sc.hybrid.safety.wind_bound = scenario.wind_bound.value_or(scenario.wind_ned.head<2>().norm());
  if (!sc.wcert_table.empty()) ApplyWcertTable(sc);
  EncounterResult result;
  if (options.baseline == Baseline::kAlways) result.baseline_flight_time = FlyAlone(sc, options);
  std::unique_ptr<HybridController> hc = Build(sc, options);
  if (observer) hc->AddObserver(*observer);
  FlyOnce(sc, options, false, *hc, result);
  if (options.baseline == Baseline::kIfActivated && !result.activations.empty()) {
    result.baseline_flight_time = FlyAlone(sc, options);
  }
  if (keep) *keep = std::move(hc);
  return result;
}

}  // namespace heliguard::sim
