// The encounter runner: builds the controller (with the user's modes), delivers the reports,
// flies, and measures; the baseline; the far-range test; the WCERT table.
#include <heliguard/sim/encounter_runner.h>

#include <heliguard/dynamics/wind.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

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

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// Distance from q to the ray {s u : s >= 0} (u a unit vector).
double DistanceToRay(const Eigen::Vector2d& q, const Eigen::Vector2d& u) {
  return (q - std::max(0.0, q.dot(u)) * u).norm();
}

// The wedge {s e : s >= 0, e between the unit vectors lo and hi counterclockwise}, narrower
// than a half turn.
struct Wedge {
  Eigen::Vector2d lo, hi;
  bool Contains(const Eigen::Vector2d& q) const { return Cross(lo, q) >= 0.0 && Cross(q, hi) >= 0.0; }
  double DistanceTo(const Eigen::Vector2d& q) const {
    return Contains(q) ? 0.0 : std::min(DistanceToRay(q, lo), DistanceToRay(q, hi));
  }
};

// Whether the segment a-b meets the ray {s u : s >= 0}.
bool SegmentMeetsRay(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& u) {
  const Eigen::Vector2d d = b - a;
  const double denom = Cross(d, u);
  if (denom == 0.0) return DistanceToRay(a, u) == 0.0 || DistanceToRay(b, u) == 0.0;
  const double s = -Cross(a, u) / denom;
  return s >= 0.0 && s <= 1.0 && (a + s * d).dot(u) >= 0.0;
}

// Distance between the segment a-b and a wedge (both convex: the nearest pair is a vertex of one
// and a side of the other), 0 where they meet.
double SegmentToWedge(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Wedge& w) {
  if (w.Contains(a) || w.Contains(b) || SegmentMeetsRay(a, b, w.lo) || SegmentMeetsRay(a, b, w.hi)) return 0.0;
  return std::min({w.DistanceTo(a), w.DistanceTo(b), DistanceToSegment(Eigen::Vector2d::Zero(), a, b)});
}

// The wedge of the directions -w over every w within `error` (m/s) of the triangle of relative
// velocities own - heli, own among `own`: where a relative position must lie to approach the
// helicopter. Empty where the velocities come within `error` of zero, or span half a turn.
std::optional<Wedge> UpstreamWedge(const Eigen::Vector2d (&own)[3], const Eigen::Vector2d& heli, double error) {
  const Eigen::Vector2d w[3] = {own[0] - heli, own[1] - heli, own[2] - heli};
  double nearest = INFINITY;
  bool left = true, right = true;  // 0 on that side of (or on) every edge
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector2d& a = w[k];
    const Eigen::Vector2d& b = w[(k + 1) % 3];
    nearest = std::min(nearest, DistanceToSegment(Eigen::Vector2d::Zero(), a, b));
    const double side = Cross(b - a, -a);
    left = left && side >= 0.0;
    right = right && side <= 0.0;
  }
  if (left || right || !(nearest > error)) return std::nullopt;
  // 0 is outside the triangle: its vertices lie within a half turn of their mean's direction.
  const Eigen::Vector2d mean = (w[0] + w[1] + w[2]) / 3.0;
  if (mean.squaredNorm() == 0.0) return std::nullopt;
  const Eigen::Vector2d c = mean.normalized();
  double lo = 0.0, hi = 0.0;
  for (const Eigen::Vector2d& v : w) {
    const double angle = std::atan2(Cross(c, v), c.dot(v));
    lo = std::min(lo, angle);
    hi = std::max(hi, angle);
  }
  const double widen = std::asin(error / nearest);
  lo -= widen;
  hi += widen;
  if (!(hi - lo < 0.95 * std::numbers::pi)) return std::nullopt;
  const double base = std::atan2(-c.y(), -c.x());
  return Wedge{{std::cos(base + lo), std::sin(base + lo)}, {std::cos(base + hi), std::sin(base + hi)}};
}

// Whether, for the rest of the run, no guarded set an intruder's track can have can hold the
// ownship: the receding test, much nearer than FarRange once the helicopters have passed.
//
// A guarded set of the closed form (either inflation) lies in {|x| <= R, y >= -R} of its
// encounter frame, R = r_min + rho (K_h lies over |x| < r above the near half of the disk of
// radius r, and the early reaction raises only its far side): within sqrt(2) R of the ray from
// the helicopter against the relative velocity. So an estimated relative position farther than
// that from every such ray, for every relative velocity the estimate can hold, is outside every
// set. The ownship is anywhere on the line from p to its waypoint (or off it by `drift`), at
// any velocity between its present one, the waypoint controller's target and rest; the
// estimate's velocity within kVelocityError (and the helicopter's own change over the track's
// lag) of the truth, its position within ten sigma of the link and that velocity error over the
// lag. The inflation is bounded by the risk radius of four times the link's sigma.
bool EveryIntruderRecedes(const Scenario& sc, const std::vector<IntruderTruth>& truth, double t,
                          const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector2d& target,
                          double drift) {
  constexpr double kVelocityError = 10.0;  // m/s
  const safety::SafetyParams& s = sc.hybrid.safety;
  const double cruise = sc.hybrid.control.position.cruise_speed;
  const Eigen::Vector2d own = p.head<2>();
  const Eigen::Vector2d velocities[3] = {v.head<2>(), target, Eigen::Vector2d::Zero()};
  const double lag = 2.0 * s.max_latency + 3.0;
  const double sigma = std::max(sc.link.position_sigma, 1.0);
  const double reach = std::sqrt(2.0) * (s.min_separation + s.InflationFor(v.norm() + cruise, 4.0 * sigma) + 10.0);
  // The samples every 0.5 s from t to the run's end, and the lag back from each: one grid, whose
  // velocities are each read once (grid[i] at t + 0.5 (i - before); none where not covered).
  const int before = static_cast<int>(std::floor(lag / 0.5));
  const int samples = static_cast<int>(std::floor((sc.duration + 0.25 - t) / 0.5)) + 1;
  std::vector<std::optional<Eigen::Vector2d>> grid;
  grid.reserve(static_cast<std::size_t>(before + std::max(samples, 0)));
  for (const IntruderTruth& h : truth) {
    if (!h.outliers.empty()) return false;  // a glitching report can start a track anywhere
    auto velocity_at = [&h](double time) -> std::optional<Eigen::Vector2d> {
      if (!h.motion->Covers(time)) return std::nullopt;
      return h.motion->StateAt(time).velocity_ned.head<2>();
    };
    grid.clear();
    for (int i = 0; i < before + samples; ++i) grid.push_back(velocity_at(t + 0.5 * (i - before)));
    for (int n = 0; n < samples; ++n) {
      const double tau = t + 0.5 * n;
      const double at = std::min(tau, sc.duration);
      if (!h.motion->Covers(at)) continue;
      const dynamics::IntruderState now = h.motion->StateAt(at);
      const Eigen::Vector2d heli_v = now.velocity_ned.head<2>();
      double turn = 0.0;  // the helicopter's change of velocity over the lag
      for (int j = 1; j <= before; ++j) {
        // The last sample, moved back to the run's end, looks back from there.
        const std::optional<Eigen::Vector2d> then =
            at == tau ? grid[static_cast<std::size_t>(before + n - j)] : velocity_at(at - 0.5 * j);
        if (then) turn = std::max(turn, (*then - heli_v).norm());
      }
      const double error = kVelocityError + turn;
      const std::optional<Wedge> upstream = UpstreamWedge(velocities, heli_v, error);
      if (!upstream) return false;
      const Eigen::Vector2d heli = now.position_ned.head<2>();
      const double clearance = reach + 10.0 * sigma + error * lag + drift + 0.25 * heli_v.norm();
      if (SegmentToWedge(own - heli, sc.waypoint_ned.head<2>() - heli, *upstream) <= clearance) return false;
    }
  }
  return true;
}

// EveryIntruderRecedes, and no intruder can come nearer than it has been (horizontally, and in
// 3-D), nor within kNearMidAirCollision's horizontal distance unless it has been: nothing the
// result records can change any more.
bool Receded(const Scenario& sc, const std::vector<IntruderTruth>& truth, double t, const dynamics::QuadrotorState& x,
             const EncounterResult& r) {
  const Eigen::Vector3d p = x.head<3>(), v = x.segment<3>(dynamics::kVelocityIndex);
  // The waypoint controller's velocity (at cruise towards the waypoint, or rest there), and how
  // far from the straight line the ownship can drift while it gets to it.
  const Eigen::Vector2d to = (sc.waypoint_ned - p).head<2>();
  const Eigen::Vector2d target =
      to.norm() > 5.0 ? Eigen::Vector2d(sc.hybrid.control.position.cruise_speed * to.normalized())
                      : Eigen::Vector2d::Zero();
  const double drift = 10.0 + 5.0 * (v.head<2>() - target).norm();
  if (!EveryIntruderRecedes(sc, truth, t, p, v, target, drift)) return false;
  double nearest = r.near_mid_air_collision ? r.min_separation_3d
                                            : std::max(r.min_separation_3d, kNearMidAirCollision.horizontal);
  for (const EncounterResult::IntruderSeparation& own : r.per_intruder) nearest = std::max(nearest, own.min_separation);
  return NothingCanComeNear(sc, truth, t, p, nearest + drift);
}

// Whether a run's automaton is the built-in one: its two modes and three transitions.
bool BuiltInsOnly(const HybridController& hc) {
  const automaton::HybridAutomaton& hybrid = hc.simulator().automaton();
  return hybrid.mode_count() == 2 &&
         std::all_of(hybrid.transitions().begin(), hybrid.transitions().end(), [](const automaton::Transition& tr) {
           return tr.name == "conflict" || tr.name == "retarget" || tr.name == "clear";
         });
}

// One flight, recorded or sampled; the arrival and (with intruders) the separation. With
// `lone_legs`, a sampled run's lone legs are LoneLeg's: the baseline's whole flight, and a run's
// tail once nothing can happen any more but it goes on to its arrival.
void FlyOnce(const Scenario& sc, const RunOptions& options, bool baseline, bool lone_legs, HybridController& hc,
             EncounterResult& r) {
  hc.Start(StartState(sc));
  const std::vector<IntruderTruth> truth = sc.Intruders();
  r.reports_delivered = options.hear_traffic ? DeliverReports(sc, truth, hc) : 0;
  r.min_separation = r.min_separation_3d = std::numeric_limits<double>::infinity();
  r.per_intruder.clear();
  for (const IntruderTruth& h : truth) r.per_intruder.push_back({h.address, h.callsign});
  const automaton::ModeId safety_mode = hc.simulator().automaton().FindMode("safety");
  const automaton::ModeId position_mode = hc.simulator().automaton().FindMode("position");
  // The receding test knows the closed form's sets and the built-in modes and transitions only.
  const bool built_ins_only = BuiltInsOnly(hc);
  const bool receding_applies = !sc.hybrid.safety.avoid_set && !sc.hybrid.safety.maneuvering && built_ins_only;
  double lone_flown = 0.0;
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
    // Not past glitching reports: one can start a track anywhere, which the early stop's far
    // test does not see.
    lone_legs = lone_legs && built_ins_only &&
                std::none_of(truth.begin(), truth.end(), [](const IntruderTruth& h) { return !h.outliers.empty(); });
    std::optional<LoneLeg> lone;
    if (lone_legs && baseline && hc.simulator().scheduled_times().empty()) lone.emplace(hc);
    for (long k = 0; k <= samples; ++k) {
      const double t = std::min(sc.duration, static_cast<double>(k) * options.sample_period);
      if (lone) {
        lone->AdvanceTo(t);
      } else {
        hc.AdvanceTo(t);
      }
      const dynamics::QuadrotorState x = lone ? lone->x() : dynamics::QuadrotorState(hc.simulator().state().x);
      const automaton::ModeId mode = lone ? position_mode : hc.simulator().state().mode;
      const Eigen::Vector3d p = x.head<3>();
      Measure(r, t, p, truth);
      if (r.flight_time < 0.0 && Arrived(p, x.segment<3>(dynamics::kVelocityIndex), sc.waypoint_ned)) {
        r.flight_time = t;
        if (baseline && options.stop_early) break;
      }
      if (!options.stop_early || k % per_second != 0 || mode == safety_mode || truth.empty()) continue;
      if (!(receding_applies && Receded(sc, truth, t, x, r)) && !NothingCanComeNear(sc, truth, t, p, far)) continue;
      if (!r.well_clear_lost && !NothingCanComeNear(sc, truth, t, p, kWellClear.horizontal)) continue;
      // A run that used the safety mode goes on to its arrival (the navigation delay needs it).
      bool activated = false;
      const automaton::EventLog& so_far = hc.simulator().events();
      for (std::size_t i = 0; i < so_far.size() && !activated; ++i) activated = so_far.to(i) == safety_mode;
      if (!activated || r.flight_time >= 0.0) break;
      // Nothing can happen any more, but the run goes on: the rest is a lone leg.
      if (lone_legs && !lone) lone.emplace(hc);
    }
    // What the lone leg flew is the mode's it began in, "position".
    if (lone) lone_flown = lone->flown();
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
  r.time_in_mode[std::string(a.mode(hc.simulator().state().mode).name())] +=
      hc.simulator().state().time - since + lone_flown;
}

double FlyAlone(const Scenario& sc, const RunOptions& options) {
  Scenario alone = sc;
  alone.intruders.clear();
  alone.recorded_intruders.clear();
  const std::unique_ptr<HybridController> hc = Build(alone, options);
  EncounterResult r;
  FlyOnce(alone, options, true, options.lone_legs, *hc, r);
  return r.flight_time;
}

}  // namespace

LoneLeg::LoneLeg(const HybridController& hc)
    : plant_(hc.plant()),
      wind_(hc.wind()),
      controller_(hc.run().controller),
      clocks_(hc.simulator().periodic_clocks()),
      scheduled_(hc.simulator().scheduled_times()),
      step_(hc.simulator().options().rk4_step),
      time_(hc.simulator().state().time),
      start_(time_),
      x_(hc.simulator().state().x),
      motors_(hc.simulator().state().discrete.values().segment<4>(HybridController::kMotors)) {
  const automaton::Simulator& sim = hc.simulator();
  if (sim.options().integrator != automaton::SimulatorOptions::Integrator::kRk4 ||
      sim.state().mode != sim.automaton().FindMode("position")) {
    throw std::logic_error("LoneLeg: the run must be in \"position\", integrated by RK4");
  }
  tick_ = clocks_.size();
  for (std::size_t i = 0; i < clocks_.size(); ++i) {
    if (clocks_[i].name == "controller") tick_ = i;
  }
  if (tick_ == clocks_.size()) throw std::logic_error("LoneLeg: the run has no controller tick");
}

void LoneLeg::AdvanceTo(double t_final) {
  if (!(t_final >= time_) || !std::isfinite(t_final)) {
    throw std::invalid_argument("LoneLeg::AdvanceTo: t_final = " + std::to_string(t_final) +
                                " s must be finite and not before the current time " + std::to_string(time_) + " s");
  }
  // Simulator::AdvanceTo's loop: the inputs due now, then a step to the next input or t_final.
  for (;;) {
    double t_input = next_ < scheduled_.size() ? scheduled_[next_] : std::numeric_limits<double>::infinity();
    for (const automaton::Simulator::InputClock& c : clocks_) t_input = std::min(t_input, Due(c));
    if (t_input <= time_) {
      for (std::size_t i = 0; i < clocks_.size(); ++i) {
        for (; Due(clocks_[i]) <= time_; ++clocks_[i].next_count) {
          if (i == tick_) motors_ = controller_.Update(x_).motors.motor_speeds;  // the waypoint law
        }
      }
      while (next_ < scheduled_.size() && scheduled_[next_] <= time_) ++next_;
      continue;
    }
    if (time_ >= t_final) return;
    // Simulator::StepOnce's RK4 step and its snapping to t_stop.
    const double t_stop = std::min(t_final, t_input);
    const bool last = time_ + step_ >= t_stop - 8.0 * std::numeric_limits<double>::epsilon() * std::abs(t_stop);
    const double h = last ? t_stop - time_ : step_;
    rk4_.Step(
        [this](double t, const dynamics::QuadrotorState& s, dynamics::QuadrotorState& xdot) {
          plant_.HeldMotorsDerivative(t, s, motors_, wind_, xdot);  // the modes' flow
        },
        time_, h, x_);
    time_ = last ? t_stop : time_ + h;
  }
}

double LoneLeg::Due(const automaton::Simulator::InputClock& c) {
  return c.first + static_cast<double>(c.next_count) * c.period;
}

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
  sc.hybrid.safety.out_of_trim_tables = safety::ReadWcertTables(sc.out_of_trim_tables);
  try {
    sc.hybrid.safety.Validate();
  } catch (const std::invalid_argument& e) {
    std::string files = sc.wcert_table;
    for (const std::string& file : sc.widened_wcert_tables) files += ", " + file;
    for (const std::string& file : sc.out_of_trim_tables) files += ", " + file;
    throw std::invalid_argument(files + ": " + e.what());
  }
  sc.wcert_table.clear();
  sc.widened_wcert_tables.clear();
  sc.out_of_trim_tables.clear();
  return table;
}

double FarRange(const Scenario& sc) {
  const safety::SafetyParams& s = sc.hybrid.safety;
  const double v = sc.WorstClosingSpeed();
  // A table's reaction time at the leg's air speed, or at the table's top air speed if that is
  // more (a maneuver's air speed is the table's to bound), at any acceleration (the largest
  // out-of-trim table's, if any).
  constexpr double kAnyAcceleration = INFINITY;
  const double cruise_air = sc.hybrid.control.position.cruise_speed + s.wind_bound;
  double reaction = s.ReactionTimeFor(v, cruise_air, kAnyAcceleration).wcert;
  if (s.wcert_table) {
    reaction = std::max(reaction, s.ReactionTimeFor(v, s.wcert_table->grid.s_max, kAnyAcceleration).wcert);
  }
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
    if (const std::optional<safety::WcertBound> w =
            s.WidenedReactionTimeFor(v, airspeed, inflation, kAnyAcceleration)) {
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
  FlyOnce(sc, options, false, options.lone_legs && observer == nullptr, *hc, result);
  if (options.baseline == Baseline::kIfActivated && !result.activations.empty()) {
    result.baseline_flight_time = FlyAlone(sc, options);
  }
  if (keep) *keep = std::move(hc);
  return result;
}

}  // namespace heliguard::sim
