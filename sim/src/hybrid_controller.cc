// The hybrid controller: modes, transitions and discrete inputs on the automaton engine.
#include <heliguard/sim/hybrid_controller.h>

#include <heliguard/common/validate.h>
#include <heliguard/safety/mode_logic.h>

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace heliguard::sim {
namespace {

namespace ha = heliguard::automaton;
namespace hd = heliguard::dynamics;
namespace hctl = heliguard::control;

void Require(bool ok, const char* field, double value, const char* range) {
  common::Require(ok, "HybridParams", field, value, range);
}

// The 6-DOF plant driven by the held motor speeds in the discrete variables, in the wind.
class PlantMode final : public ha::Mode {
 public:
  PlantMode(std::string name, const hd::QuadrotorPlant& plant, const hd::WindModel* wind)
      : name_(std::move(name)), plant_(plant), wind_(wind) {}
  std::string_view name() const override { return name_; }
  Eigen::Index state_size() const override { return 12; }
  void Flow(double t, const ha::Vector& x, const ha::Vector& d, ha::Vector& xdot) const override {
    hd::QuadrotorState out;
    plant_.HeldMotorsDerivative(t, x, d.segment<4>(HybridController::kMotors), wind_, out);
    xdot = out;
  }

 private:
  std::string name_;
  const hd::QuadrotorPlant& plant_;
  const hd::WindModel* wind_;
};

Eigen::Vector2d Velocity2(const ha::Vector& x) { return x.segment<2>(hd::kVelocityIndex); }

void Log(const HybridRun& run, double t, std::string text) {
  if (run.observers == nullptr || run.observers->empty()) return;
  const LogEntry entry{t, std::move(text)};
  for (RunObserver* o : *run.observers) o->OnLog(entry);
}

// Log() of a printf-formatted line (up to 255 characters).
[[gnu::format(printf, 3, 4)]] void Logf(const HybridRun& run, double t, const char* format, ...) {
  if (run.observers == nullptr || run.observers->empty()) return;
  char text[256];
  std::va_list args;
  va_start(args, format);
  std::vsnprintf(text, sizeof text, format, args);
  va_end(args);
  Log(run, t, text);
}

// The log line of a guarded set built outside the WCERT table's grid (ReportResult::outside_envelope).
void LogOutsideEnvelope(const HybridRun& run, double t, std::uint32_t address, const ha::Vector& x) {
  const std::optional<std::size_t> i = run.safety.FindTrack(address);
  if (!i || run.safety.guarded_set(*i) == nullptr) return;
  const reach::GuardedSet& set = *run.safety.guarded_set(*i);
  Logf(run, t,
       "intruder %06X outside the WCERT table's grid (relative speed %.1f m/s, air speed up to %.1f m/s): "
       "reaction time %.2f s by the out-of-grid policy",
       static_cast<unsigned>(address), set.speed(), Velocity2(x).norm() + run.safety.params().wind_bound,
       set.reaction_time());
}

// The parameters checked, with the cruise capped by the envelope protection
// (SafetyParams::CruiseCap).
HybridParams Protected(const HybridParams& p) {
  p.Validate();
  HybridParams capped = p;
  capped.control.position.cruise_speed = FlownCruise(p);
  return capped;
}

}  // namespace

double FlownCruise(const HybridParams& p) {
  double cruise = p.control.position.cruise_speed;
  cruise = std::min(cruise, p.safety.CruiseCap());
  return cruise;
}

void HybridParams::Validate() const {
  quad.Validate();
  control.Validate();
  safety.Validate();
  Require(std::isfinite(step) && step > 0.0, "step", step, "finite and > 0 s");
  Require(std::isfinite(gps_rate) && gps_rate > 0.0, "gps_rate", gps_rate, "finite and > 0 Hz");
  Require(std::isfinite(gps_sigma) && gps_sigma >= 0.0, "gps_sigma", gps_sigma, "finite and >= 0 m");
  Require(std::isfinite(gps_correlation_time) && gps_correlation_time >= 0.0, "gps_correlation_time",
          gps_correlation_time, "finite and >= 0 s");
  Require(std::isfinite(track_check_period) && track_check_period > 0.0, "track_check_period",
          track_check_period, "finite and > 0 s");
  Require(std::isfinite(telemetry_period) && telemetry_period > 0.0, "telemetry_period", telemetry_period,
          "finite and > 0 s");
}

// The controller's description. Every function of its automaton refers to it (never to a
// HybridController, whose clones share it) and finds the run in the discrete state.
struct HybridController::System {
  System(const HybridParams& p, const Eigen::Vector3d& waypoint_ned, std::shared_ptr<const dynamics::WindModel> w)
      : params(Protected(p)),
        waypoint(waypoint_ned),
        wind(std::move(w)),
        plant(p.quad),
        max_force(safety::MaxManeuverForce(p.quad)) {}

  // The built-in modes, transitions and periodic inputs.
  void AddBuiltIns();
  // The automaton a run flies: the built-ins, the user's modes, and the user's transitions with
  // the semantics of the modes they leave and enter (WithModeSemantics).
  ha::HybridAutomaton BuildAutomaton() const;
  ha::Transition WithModeSemantics(ha::Transition transition) const;
  // A fresh run: flight controller at the mission waypoint, reset at x0; safety controller; GPS noise.
  HybridRun NewRun(const hd::QuadrotorState& x0, const std::vector<RunObserver*>* observers) const;
  // The maneuver's set-up, for every transition into safety: theta*, range, intruder, altitude,
  // the record and the log line.
  void BeginManeuver(HybridRun& run, double t, const ha::Vector& x, ha::DiscreteState& d) const;
  // The 500 Hz controller tick: the current mode's law, and the telemetry.
  void Tick(HybridRun& run, double t, ha::ModeId mode, const ha::Vector& x, ha::DiscreteState& d) const;
  safety::PutOff PutOffAt(const ha::Vector& x, const ha::Vector& d) const;
  // The heights the ownship can reach (the plant's height; no height error is modelled): in
  // "position" and "safety" between its height and the waypoint's (the maneuver holds its
  // altitude), in a user's mode anywhere its climb limit takes it.
  safety::OwnVertical OwnVerticalOf(ha::ModeId mode, const ha::Vector& x) const {
    const double z = x[hd::kPositionIndex + 2];
    if (mode < kFirstUserMode) return {std::min(z, waypoint.z()), std::max(z, waypoint.z()), 0.0, std::nullopt};
    return {z, z, params.control.position.max_vertical_speed, std::nullopt};
  }

  // The ownship's horizontal acceleration, m/s^2: the plant's flow at x with the motors held
  // (what an IMU measures), for the reaction times of starts out of trim. Allocation-free.
  double AccelerationOf(double t, const ha::Vector& x, const ha::Vector& d) const {
    hd::QuadrotorState xdot;
    plant.HeldMotorsDerivative(t, x, d.segment<4>(HybridController::kMotors), wind.get(), xdot);
    return xdot.segment<2>(hd::kVelocityIndex).norm();
  }

  // The clear guard without the exit check: the paper's rule, or the maneuvering set's clear.
  static double ClearRule(double t, const ha::Vector& x, const ha::DiscreteState& d);
  // The exit check (SafetyParams::checked_exit), at each GPS fix: kReturnMargin is the margin of
  // the predicted return in "safety" once ClearRule holds, else -1.
  void CheckExit(double t, ha::ModeId mode, const ha::Vector& x, ha::DiscreteState& d) const;

  static constexpr ha::ModeId kSafetyMode = 1;     // "position" is 0
  static constexpr ha::ModeId kFirstUserMode = 2;  // "position" and "safety" come first
  HybridParams params;
  Eigen::Vector3d waypoint;
  std::shared_ptr<const dynamics::WindModel> wind;
  dynamics::QuadrotorPlant plant;
  double max_force;  // MaxManeuverForce(params.quad), m/s^2
  long telemetry_every = 1;
  ha::HybridAutomaton automaton;  // the built-ins and the user's modes
  std::vector<ControlLaw> laws;   // by mode id
  std::vector<ModeHooks> hooks;   // by mode id
  std::vector<ha::Transition> user_transitions;                // wrapped at Start()
  std::vector<std::pair<std::string, double>> user_discrete;  // name and initial value, in order
  std::vector<std::pair<std::string, std::any>> user_data;    // name and initial value, in order
};

HybridController::HybridController(const HybridParams& params, const Eigen::Vector3d& waypoint_ned,
                                   std::shared_ptr<const dynamics::WindModel> wind, ControllerSetup setup)
    : system_(std::make_shared<System>(params, waypoint_ned, std::move(wind))) {
  system_->AddBuiltIns();
  if (setup) setup(*this);
}

HybridController::~HybridController() = default;

void HybridController::System::AddBuiltIns() {
  const System* sys = this;
  telemetry_every = std::max(1L, std::lround(params.telemetry_period / (1.0 / params.control.rate_hz)));
  automaton.AddMode(std::make_shared<PlantMode>("position", plant, wind.get()));
  hooks.resize(2);  // "position" and "safety" have none: their transitions are this class's
  laws.push_back([](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::DiscreteState& d) {
    SetMotors(fc.Update(x).motors, d);
  });
  automaton.AddMode(std::make_shared<PlantMode>("safety", plant, wind.get()));
  laws.push_back([sys](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::DiscreteState& ds) {
    const ha::Vector& d = ds;
    // With compensate_drag, the drag of the air velocity: (ct/m) v of the ground velocity,
    // plus the wind's share that the waypoint controller had learned when the maneuver began.
    const HybridParams& p = sys->params;
    const safety::ManeuverForce f = safety::ManeuverForceFor(d[kHeading], p.safety.max_acceleration,
                                             p.safety.compensate_drag,
                                             p.quad.translational_drag / p.quad.mass,
                                             x.segment<2>(hd::kVelocityIndex), d.segment<2>(kWindDrag),
                                             sys->max_force);
    const hctl::AttitudeReference ref = Run(ds).safety.AttitudeFor(f.heading, f.acceleration, x[hd::kAttitudeIndex + 2],
                                                          fc.target_yaw(), p.safety.compensate_drag);
    SetMotors(fc.TrackAttitudeHoldingAltitude(x, ref, d[kAltitude]).motors, ds);
  });

  ha::Transition conflict;
  conflict.name = "conflict";
  conflict.source = "position";
  conflict.target = "safety";
  conflict.guard.function = [](double t, const ha::Vector& x, const ha::DiscreteState& d) {
    return Run(d).safety.Margin(t, OwnFix(x, d), Velocity2(x));
  };
  conflict.guard.direction = ha::TriggerDirection::kPositiveToNonPositive;
  // A level: "position" entered already inside a set (a user's transition, a GPS fix) fires it.
  conflict.guard.level = true;
  conflict.reset = [sys](double t, const ha::Vector& pre, ha::DiscreteState& d, ha::Vector& post) {
    post = pre;
    HybridRun& run = Run(d);
    d.values().segment<2>(kWindDrag) = run.controller.disturbance_estimate();
    sys->BeginManeuver(run, t, pre, d);
  };
  automaton.AddTransition(conflict);

  // Another helicopter's set entered during a maneuver: re-aim at the most urgent intruder.
  ha::Transition retarget;
  retarget.name = "retarget";
  retarget.source = "safety";
  retarget.target = "safety";
  retarget.guard.function = [](double t, const ha::Vector& x, const ha::DiscreteState& d) {
    const HybridRun& run = Run(d);
    return run.safety.MarginExcept(run.avoided.value_or(0), t, OwnFix(x, d), Velocity2(x));
  };
  retarget.guard.direction = ha::TriggerDirection::kPositiveToNonPositive;
  // The maneuver goes on: the wind drag learned before it is kept (the waypoint controller's
  // integral has since been fed the maneuver's velocity errors).
  retarget.reset = [sys](double t, const ha::Vector& pre, ha::DiscreteState& d, ha::Vector& post) {
    post = pre;
    sys->BeginManeuver(Run(d), t, pre, d);
  };
  automaton.AddTransition(retarget);

  ha::Transition clear;
  clear.name = "clear";
  clear.source = "safety";
  clear.target = "position";
  clear.guard.function = [](double t, const ha::Vector& x, const ha::DiscreteState& d) {
    const double rule = ClearRule(t, x, d);
    return Run(d).safety.params().checked_exit ? std::min(rule, d[kReturnMargin]) : rule;
  };
  clear.guard.direction = ha::TriggerDirection::kNonPositiveToPositive;
  clear.reset = [sys](double t, const ha::Vector& pre, ha::DiscreteState& d, ha::Vector& post) {
    post = pre;
    HybridRun& run = Run(d);
    // With the compensating maneuver, the waypoint controller takes over with the wind drag it
    // had learned before it (the paper's maneuver: from zero, as the paper's controller would).
    run.controller.Reset(hd::QuadrotorState(pre), sys->params.safety.compensate_drag
                                                       ? Eigen::Vector2d(d.values().segment<2>(kWindDrag))
                                                       : Eigen::Vector2d::Zero());
    // The avoided intruder's set is brought up to date by the next report or track check: a
    // discrete update, where a jump of the conflict guard is seen (a rebuild here, inside the
    // jump, would only arm the guard if the ownship were outside the new set).
    const std::optional<std::size_t> i = run.avoided ? run.safety.FindTrack(*run.avoided) : std::nullopt;
    const bool sets_clear = i && run.safety.maneuvering_guarded(*i) &&
                            run.safety.ManeuveringMarginNow(*i, t, OwnFix(pre, d), Velocity2(pre)) >
                                run.safety.params().maneuvering_clear;
    run.safety.Unfreeze();
    run.avoided.reset();
    const char* checked = sys->params.safety.checked_exit ? ", its return checked clear" : "";
    Logf(run, t, "%s%s",
         !i           ? "safety off: the intruder's track was dropped"
         : sets_clear ? "safety off: clear of the maneuvering set by its margin, and of every other set"
                      : "safety off: past the closest approach, range above its value at activation",
         i ? checked : "");
  };
  automaton.AddTransition(clear);

  // The periodic inputs, in this order: the tracks check, the GPS fix and the controller tick.
  automaton.AddPeriodicInput({"tracks", params.track_check_period, 0.0,
                              [sys](double t, ha::ModeId mode, const ha::Vector& x, ha::DiscreteState& d) {
                                HybridRun& run = Run(d);
                                run.dropped.clear();
                                run.outside.clear();
                                run.safety.DropStale(t, run.dropped);
                                run.safety.SetOwnVertical(sys->OwnVerticalOf(mode, x));
                                run.safety.SetOwnAcceleration(sys->AccelerationOf(t, x, d));
                                run.safety.Maintain(t, Velocity2(x), sys->PutOffAt(x, d), &run.outside);
                                for (std::uint32_t a : run.dropped) {
                                  Logf(run, t, "track %06X dropped: no report for %.1f s", static_cast<unsigned>(a),
                                       sys->params.safety.track.stale_after);
                                }
                                for (std::uint32_t a : run.outside) LogOutsideEnvelope(run, t, a, x);
                              }});
  // e_k = phi e_{k-1} + sigma sqrt(1 - phi^2) n_k keeps the variance sigma^2 at every fix.
  const double phi = params.gps_correlation_time > 0.0
                         ? std::exp(-1.0 / (params.gps_rate * params.gps_correlation_time))
                         : 0.0;
  automaton.AddPeriodicInput({"gps", 1.0 / params.gps_rate, 0.0,
                              [sys, phi](double, ha::ModeId, const ha::Vector&, ha::DiscreteState& d) {
                                HybridRun& run = Run(d);
                                const double keep = run.gps_started ? phi : 0.0;
                                const double fresh = sys->params.gps_sigma * std::sqrt(1.0 - keep * keep);
                                d[kGpsError] = keep * d[kGpsError] + fresh * run.gps_noise.Next();
                                d[kGpsError + 1] = keep * d[kGpsError + 1] + fresh * run.gps_noise.Next();
                                run.gps_started = true;
                              }});
  if (params.safety.checked_exit) {
    automaton.AddPeriodicInput({"exit check", 1.0 / params.gps_rate, 0.0,
                                [sys](double t, ha::ModeId mode, const ha::Vector& x, ha::DiscreteState& d) {
                                  sys->CheckExit(t, mode, x, d);
                                }});
  }
  automaton.AddPeriodicInput({"controller", 1.0 / params.control.rate_hz, 0.0,
                              [sys](double t, ha::ModeId mode, const ha::Vector& x, ha::DiscreteState& d) {
                                sys->Tick(Run(d), t, mode, x, d);
                              }});
}

double HybridController::System::ClearRule(double t, const ha::Vector& x, const ha::DiscreteState& d) {
  // Without a track of the avoided intruder it holds (1); the clear reset logs why.
  const HybridRun& run = Run(d);
  return safety::ClearRule(run.safety, run.avoided, d[kRange], t, OwnFix(x, d), Velocity2(x));
}

void HybridController::System::CheckExit(double t, ha::ModeId mode, const ha::Vector& x, ha::DiscreteState& d) const {
  d[kReturnMargin] = -1.0;
  if (mode != kSafetyMode || !(ClearRule(t, x, d) > 0.0)) return;
  HybridRun& run = Run(d);
  // The return from the fix and the true velocity (as the guards see them), with the wind drag
  // the waypoint controller will resume with.
  const Eigen::Vector2d drag =
      params.safety.compensate_drag ? Eigen::Vector2d(d.values().segment<2>(kWindDrag)) : Eigen::Vector2d::Zero();
  d[kReturnMargin] = safety::ExitMargin(run.safety, t, OwnFix(x, d), Velocity2(x),
                                        hctl::HorizontalSpecificForce(hd::QuadrotorState(x), params.quad.gravity),
                                        run.controller.waypoint().head<2>(), drag, params.quad,
                                        params.control.position, run.prediction);
}

void HybridController::System::BeginManeuver(HybridRun& run, double t, const ha::Vector& pre,
                                             ha::DiscreteState& d) const {
  const safety::ManeuverStart start =
      safety::StartManeuver(run.safety, t, OwnFix(pre, d), Velocity2(pre), params.quad, d.values().segment<2>(kWindDrag));
  const safety::SafetyDecision& decision = start.decision;
  const safety::HeadingChoice& choice = start.heading;
  d[kHeading] = choice.heading;
  d[kRange] = decision.range;
  run.avoided.reset();
  if (decision.intruder) run.avoided = run.safety.track(*decision.intruder).address();
  d[kAltitude] = pre[hd::kPositionIndex + 2];
  d[kReturnMargin] = -1.0;  // not checked yet
  constexpr double kDeg = 180.0 / 3.141592653589793;
  if (choice.replaced) {
    Logf(run, t,
         "safety on: intruder %06X, heading %.1f deg (eq. 6's %.1f deg would pass at %.1f m under drag, this one at "
         "%.1f m), range %.1f m",
         static_cast<unsigned>(run.avoided.value_or(0)), choice.heading * kDeg, decision.heading * kDeg,
         choice.closed_form_miss, choice.miss, decision.range);
  } else {
    Logf(run, t, "safety on: intruder %06X, heading %.1f deg, range %.1f m",
         static_cast<unsigned>(run.avoided.value_or(0)), decision.heading * kDeg, decision.range);
  }
  ActivationRecord record;
  record.time = t;
  record.intruder = run.avoided.value_or(0);
  record.heading = choice.heading;
  record.closed_form_heading = decision.heading;
  record.heading_replaced = choice.replaced;
  record.range = decision.range;
  if (decision.intruder) {
    const std::size_t i = *decision.intruder;
    const safety::IntruderTrack& track = run.safety.track(i);
    const reach::GuardedSet* set = run.safety.guarded_set(i);
    const Eigen::Vector2d rel_v = Velocity2(pre) - track.velocity();
    const reach::EncounterFrame frame = reach::EncounterFrame::For(rel_v);
    const Eigen::Vector2d heli = track.PositionAt(t);
    for (const Eigen::Vector2d& p : set->polygon().rings().front()) {
      record.guarded_set.push_back(heli + frame.ToWorld(p));
    }
    record.set_speed = set->speed();
    record.confirmed_speed = run.safety.confirmed_speed(i);
    record.reaction_time = set->reaction_time();
    record.inflation = set->inflation();
    record.own_fix = OwnFix(pre, d);
    record.fix_error = d.values().segment<2>(kGpsError);
    record.own_velocity = Velocity2(pre);
    record.relative = {OwnFix(pre, d) - heli, rel_v};
    const Eigen::Vector2d p = reach::GuardedSet::ToEncounter(record.relative);
    double lo = 0.0, hi = 0.0;
    if (set->polygon().VerticalExtent(p.x(), lo, hi)) record.depth = std::max(hi - p.y(), 0.0);
  }
  run.activations.push_back(std::move(record));
  if (run.observers != nullptr) {
    for (RunObserver* o : *run.observers) o->OnActivation(run.activations.back());
  }
  if (run.avoided) {
    run.safety.Freeze(*run.avoided);
  } else {
    run.safety.Unfreeze();
  }
}

void HybridController::AddMode(const std::string& name, ControlLaw law, ModeHooks hooks) {
  if (sim_) throw std::logic_error("HybridController::AddMode('" + name + "'): after Start()");
  if (!law) throw std::invalid_argument("HybridController::AddMode('" + name + "'): empty control law");
  System& sys = *system_;
  sys.automaton.AddMode(std::make_shared<PlantMode>(name, sys.plant, sys.wind.get()));
  sys.laws.push_back(std::move(law));
  sys.hooks.push_back(std::move(hooks));
}

void HybridController::AddTransition(automaton::Transition transition) {
  if (sim_) throw std::logic_error("HybridController::AddTransition('" + transition.name + "'): after Start()");
  system_->user_transitions.push_back(std::move(transition));
}

Eigen::Index HybridController::AddDiscrete(const std::string& name, Eigen::Index size, double initial) {
  if (sim_) throw std::logic_error("HybridController::AddDiscrete('" + name + "'): after Start()");
  if (size <= 0) {
    throw std::invalid_argument("HybridController::AddDiscrete('" + name + "'): size = " + std::to_string(size) +
                                " must be > 0");
  }
  std::vector<std::pair<std::string, double>>& slots = system_->user_discrete;
  const Eigen::Index first = kDiscreteSize + static_cast<Eigen::Index>(slots.size());
  for (Eigen::Index i = 0; i < size; ++i) slots.emplace_back(name, initial);
  return first;
}

std::size_t HybridController::AddUserData(const std::string& name, std::any initial) {
  if (sim_) throw std::logic_error("HybridController::AddData('" + name + "'): after Start()");
  system_->user_data.emplace_back(name, std::move(initial));
  return system_->user_data.size() - 1;
}

const Eigen::Vector3d& HybridController::mission_waypoint() const { return system_->waypoint; }
const HybridParams& HybridController::params() const { return system_->params; }
const dynamics::QuadrotorPlant& HybridController::plant() const { return system_->plant; }
const dynamics::WindModel* HybridController::wind() const { return system_->wind.get(); }

const automaton::Simulator& HybridController::simulator() const {
  if (!sim_) throw std::logic_error("HybridController: call Start() first");
  return *sim_;
}

ha::Transition HybridController::System::WithModeSemantics(ha::Transition tr) const {
  // Resolved here, not in the reset: the names are checked by the automaton's Validate().
  const bool from_safety = tr.source == "safety", to_safety = tr.target == "safety";
  const bool to_position = tr.target == "position" && tr.source != "position";
  const ModeHooks* exit_hooks = nullptr;
  const ModeHooks* enter_hooks = nullptr;
  for (ha::ModeId id = kFirstUserMode; id < automaton.mode_count(); ++id) {
    if (automaton.mode(id).name() == tr.source) exit_hooks = &hooks[id];
    if (automaton.mode(id).name() == tr.target) enter_hooks = &hooks[id];
  }
  tr.reset = [sys = this, user = std::move(tr.reset), name = tr.name, from_safety, to_safety, to_position,
              exit_hooks, enter_hooks](double t, const ha::Vector& pre, ha::DiscreteState& d, ha::Vector& post) {
    if (user) {
      user(t, pre, d, post);
    } else {
      post = pre;
    }
    HybridRun& run = Run(d);
    const hd::QuadrotorState x = post;
    if (exit_hooks && exit_hooks->on_exit) exit_hooks->on_exit(t, x, run.controller, d);
    if (from_safety && !to_safety) {
      run.safety.Unfreeze();
      run.avoided.reset();
      Log(run, t, "safety off: by transition '" + name + "'");
    }
    if (to_position) {
      // Out of a maneuver as "clear" does (with the wind drag learned before it, for the
      // compensating maneuver); out of a user's mode with what the controller has learned.
      const Eigen::Vector2d learned = !from_safety ? run.controller.disturbance_estimate()
                                      : sys->params.safety.compensate_drag
                                          ? Eigen::Vector2d(d.values().segment<2>(kWindDrag))
                                          : Eigen::Vector2d::Zero();
      run.controller.Reset(x, learned);
    }
    if (to_safety) {
      if (!from_safety) d.values().segment<2>(kWindDrag) = run.controller.disturbance_estimate();
      sys->BeginManeuver(run, t, post, d);
    }
    if (enter_hooks && enter_hooks->on_enter) enter_hooks->on_enter(t, x, run.controller, d);
  };
  return tr;
}

void HybridController::SetMotors(const dynamics::MotorCommand& command, automaton::Vector& d) {
  d.segment<4>(kMotors) = command.motor_speeds;
}

Eigen::Vector2d HybridController::OwnFix(const automaton::Vector& x, const automaton::Vector& d) {
  return x.segment<2>(hd::kPositionIndex) + d.segment<2>(kGpsError);
}

safety::PutOff HybridController::System::PutOffAt(const ha::Vector& x, const ha::Vector& d) const {
  // Until the next track check; two fixes differ by 6 sigma sqrt(2) at most, all but surely.
  return {OwnFix(x, d), params.track_check_period, 6.0 * std::sqrt(2.0) * params.gps_sigma};
}

void HybridController::System::Tick(HybridRun& run, double t, ha::ModeId mode, const ha::Vector& x,
                                    ha::DiscreteState& d) const {
  const hd::QuadrotorState s = x;
  run.mode = mode;
  laws[mode](t, s, run.controller, d);
  if (run.ticks++ % telemetry_every == 0 && run.observers != nullptr && !run.observers->empty()) {
    const TelemetrySample sample{t, mode, run.controller.output().attitude.angles,
                                 run.controller.output().motors.applied[0]};
    for (RunObserver* o : *run.observers) o->OnTelemetry(sample);
  }
}

void HybridController::AddObserver(RunObserver& observer) {
  observers_.push_back(&observer);
  if (sim_) sim_->AddObserver(observer);
}

ha::HybridAutomaton HybridController::System::BuildAutomaton() const {
  ha::HybridAutomaton built = automaton;
  // The built-in laws write the motors alone, which no built-in guard reads; a user's mode or
  // transition may read what its law writes.
  if (built.mode_count() == 2 && user_transitions.empty()) built.periodic_input("controller").leaves_guards = true;
  for (const ha::Transition& tr : user_transitions) built.AddTransition(WithModeSemantics(tr));
  return built;
}

HybridRun HybridController::System::NewRun(const hd::QuadrotorState& x0,
                                           const std::vector<RunObserver*>* observers) const {
  HybridRun run{.controller = hctl::FlightController(params.quad, params.control),
                .safety = safety::SafetyController(params.safety),
                .gps_noise = dynamics::GaussianNoise(params.seed),
                .observers = observers};
  run.controller.SetWaypoint(waypoint);
  run.controller.Reset(x0);
  for (const auto& [name, initial] : user_data) run.user_data.push_back(initial);
  return run;
}

void HybridController::Start(const dynamics::QuadrotorState& x0, double t0) {
  const System& sys = *system_;
  ha::SimulatorOptions options;
  options.integrator = ha::SimulatorOptions::Integrator::kRk4;
  options.rk4_step = sys.params.step;
  options.record_steps = sys.params.record_steps;
  auto sim = std::make_unique<ha::Simulator>(sys.BuildAutomaton(), options);
  for (RunObserver* o : observers_) sim->AddObserver(*o);
  ha::Vector d = ha::Vector::Zero(kDiscreteSize + static_cast<Eigen::Index>(sys.user_discrete.size()));
  for (std::size_t i = 0; i < sys.user_discrete.size(); ++i) {
    d[kDiscreteSize + static_cast<Eigen::Index>(i)] = sys.user_discrete[i].second;
  }
  sim->Initialize("position", t0, x0, d, sys.NewRun(x0, &observers_));
  sim_ = std::move(sim);
}

void HybridController::Deliver(const dynamics::AdsbReport& report) {
  if (!sim_) throw std::logic_error("HybridController::Deliver: call Start() first");
  const System* sys = system_.get();
  sim_->ScheduleEvent("adsb", report.time_of_receipt,
                      [sys, report](double t, const ha::Vector& x, ha::DiscreteState& d) {
                        HybridRun& run = Run(d);
                        const unsigned address = report.address;
                        run.safety.SetOwnVertical(sys->OwnVerticalOf(run.mode, x));
                        run.safety.SetOwnAcceleration(sys->AccelerationOf(t, x, d));
                        const safety::ReportResult result = run.safety.OnReport(report, Velocity2(x), sys->PutOffAt(x, d));
                        const safety::IntruderTrack& track = run.safety.track(result.track);
                        if (track.velocity_flag_raised()) {
                          ++run.velocity_flags;
                          Logf(run, t, "track %06X flagged: its reported velocity is %.1f m/s beyond the tolerance "
                               "from where its positions went", address, track.velocity_mismatch());
                        }
                        if (result.outside_envelope) LogOutsideEnvelope(run, t, report.address, x);
                        if (result.outcome == safety::ReportOutcome::kRejected) {
                          ++run.reports_rejected;
                          Logf(run, t, "report from %06X rejected: inconsistent with its track", address);
                        } else if (result.outcome == safety::ReportOutcome::kRestarted) {
                          ++run.track_restarts;
                          Logf(run, t, "track %06X restarted from its last two reports", address);
                        }
                      });
}

std::unique_ptr<HybridController> HybridController::Clone() const {
  if (!sim_) throw std::logic_error("HybridController::Clone: call Start() first");
  std::unique_ptr<HybridController> c(new HybridController(system_));
  c->sim_ = std::make_unique<ha::Simulator>(*sim_);
  std::any_cast<HybridRun&>(c->sim_->data()).observers = &c->observers_;
  return c;
}

void HybridController::ReserveUntil(double t) {
  if (!sim_) throw std::logic_error("HybridController::ReserveUntil: call Start() first");
  const double span = std::max(0.0, t - sim_->state().time);
  // One point per step, plus jumps and event points (a few per second).
  const auto points = static_cast<std::size_t>(span / system_->params.step) + 16 * static_cast<std::size_t>(span + 1.0);
  sim_->ReserveTrajectory(points, 12);
}

void HybridController::AdvanceTo(double t) {
  if (!sim_) throw std::logic_error("HybridController::AdvanceTo: call Start() first");
  sim_->AdvanceTo(t);
}

}  // namespace heliguard::sim
