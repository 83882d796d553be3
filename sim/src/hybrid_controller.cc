// The hybrid controller: modes, transitions and discrete inputs on the automaton engine.
#include <heliguard/sim/hybrid_controller.h>

#include <heliguard/common/validate.h>

#include <cmath>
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
    const hd::QuadrotorState s = x;
    const Eigen::Vector3d wind = wind_ ? wind_->VelocityAt(t, hd::Position(s)) : Eigen::Vector3d::Zero();
    const hd::PlantInput in =
        plant_.InputFromMotors(d.segment<4>(HybridController::kMotors), wind);
    hd::QuadrotorState out;
    plant_.Derivative(s, in, out);
    xdot = out;
  }

 private:
  std::string name_;
  const hd::QuadrotorPlant& plant_;
  const hd::WindModel* wind_;
};

Eigen::Vector2d Velocity2(const ha::Vector& x) { return x.segment<2>(hd::kVelocityIndex); }

}  // namespace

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

HybridController::HybridController(const HybridParams& params, const Eigen::Vector3d& waypoint_ned,
                                   std::shared_ptr<const dynamics::WindModel> wind, ControllerSetup setup)
    : params_((params.Validate(), params)),
      waypoint_(waypoint_ned),
      wind_(std::move(wind)),
      plant_(params.quad),
      controller_(params.quad, params.control),
      safety_(params.safety),
      gps_noise_(params.seed) {
  controller_.SetWaypoint(waypoint_);
  telemetry_every_ = std::max(1L, std::lround(params_.telemetry_period / controller_.period()));

  automaton_.AddMode(std::make_shared<PlantMode>("position", plant_, wind_.get()));
  hooks_.resize(2);  // "position" and "safety" have none: their transitions are this class's
  laws_.push_back([](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
    SetMotors(fc.Update(x).motors, d);
  });
  safety_mode_ = automaton_.AddMode(std::make_shared<PlantMode>("safety", plant_, wind_.get()));
  max_force_ = safety::MaxManeuverForce(params_.quad);
  laws_.push_back([this](double, const hd::QuadrotorState& x, hctl::FlightController& fc, ha::Vector& d) {
    // With compensate_drag, the drag of the air velocity: (ct/m) v of the ground velocity,
    // plus the wind's share that the waypoint controller had learned when the maneuver began.
    const safety::ManeuverForce f = safety::ManeuverForceFor(d[kHeading], params_.safety.max_acceleration,
                                             params_.safety.compensate_drag,
                                             params_.quad.translational_drag / params_.quad.mass,
                                             x.segment<2>(hd::kVelocityIndex), d.segment<2>(kWindDrag),
                                             max_force_);
    const hctl::AttitudeReference ref = safety_.AttitudeFor(f.heading, f.acceleration, x[hd::kAttitudeIndex + 2],
                                                          fc.target_yaw(), params_.safety.compensate_drag);
    SetMotors(fc.TrackAttitudeHoldingAltitude(x, ref, d[kAltitude]).motors, d);
  });

  ha::Transition conflict;
  conflict.name = "conflict";
  conflict.source = "position";
  conflict.target = "safety";
  conflict.guard.function = [this](double t, const ha::Vector& x, const ha::Vector& d) {
    return safety_.Margin(t, OwnFix(x, d), Velocity2(x));
  };
  conflict.guard.direction = ha::TriggerDirection::kPositiveToNonPositive;
  // A level: "position" entered already inside a set (a user's transition, a GPS fix) fires it.
  conflict.guard.level = true;
  conflict.reset = [this](double t, const ha::Vector& pre, ha::Vector& d, ha::Vector& post) {
    post = pre;
    d.segment<2>(kWindDrag) = controller_.disturbance_estimate();
    BeginManeuver(t, pre, d);
  };
  automaton_.AddTransition(conflict);

  // Another helicopter's set entered during a maneuver: re-aim at the most urgent intruder.
  ha::Transition retarget;
  retarget.name = "retarget";
  retarget.source = "safety";
  retarget.target = "safety";
  retarget.guard.function = [this](double t, const ha::Vector& x, const ha::Vector& d) {
    return safety_.MarginExcept(avoided_.value_or(0), t, OwnFix(x, d),
                                Velocity2(x));
  };
  retarget.guard.direction = ha::TriggerDirection::kPositiveToNonPositive;
  // The maneuver goes on: the wind drag learned before it is kept (the waypoint controller's
  // integral has since been fed the maneuver's velocity errors).
  retarget.reset = [this](double t, const ha::Vector& pre, ha::Vector& d, ha::Vector& post) {
    post = pre;
    BeginManeuver(t, pre, d);
  };
  automaton_.AddTransition(retarget);

  ha::Transition clear;
  clear.name = "clear";
  clear.source = "safety";
  clear.target = "position";
  clear.guard.function = [this](double t, const ha::Vector& x, const ha::Vector& d) {
    const int i = avoided_ ? safety_.FindTrack(*avoided_) : -1;
    if (i < 0) return 1.0;  // no track (or it is gone): nothing left to avoid (logged as such below)
    const safety::IntruderTrack& track = safety_.track(static_cast<std::size_t>(i));
    const Eigen::Vector2d rel = OwnFix(x, d) - track.PositionAt(t);
    const Eigen::Vector2d rel_v = Velocity2(x) - track.velocity();
    // Past the closest approach (the along-track coordinate x . v / |v| is positive) and the
    // range above its value at activation: both, so that a GPS fix jumping the range up right
    // after activation does not end the maneuver.
    const double along = rel.dot(rel_v) / std::max(rel_v.norm(), 1e-6);
    // And not while inside any set: another intruder's re-targets the maneuver instead, and
    // "position" entered inside the avoided one's would fire the (level) conflict guard at once.
    const double sets = safety_.Margin(t, OwnFix(x, d), Velocity2(x));
    return std::min({rel.norm() - d[kRange], along, sets});
  };
  clear.guard.direction = ha::TriggerDirection::kNonPositiveToPositive;
  clear.reset = [this](double t, const ha::Vector& pre, ha::Vector& d, ha::Vector& post) {
    post = pre;
    // With the compensating maneuver, the waypoint controller takes over with the wind drag it
    // had learned before it (the paper's maneuver: from zero, as the paper's controller would).
    controller_.Reset(hd::QuadrotorState(pre), params_.safety.compensate_drag ? Eigen::Vector2d(d.segment<2>(kWindDrag))
                                                                              : Eigen::Vector2d::Zero());
    // The avoided intruder's set is brought up to date by the next report or track check: a
    // discrete update, where a jump of the conflict guard is seen (a rebuild here, inside the
    // jump, would only arm the guard if the ownship were outside the new set).
    safety_.Freeze(-1);
    const bool gone = !avoided_ || safety_.FindTrack(*avoided_) < 0;
    avoided_.reset();
    Log(t, gone ? "safety off: the intruder's track was dropped"
                : "safety off: past the closest approach, range above its value at activation");
  };
  automaton_.AddTransition(clear);
  setup_ = std::move(setup);
  if (setup_) setup_(*this);
}

void HybridController::BeginManeuver(double t, const ha::Vector& pre, ha::Vector& d) {
  const safety::SafetyDecision decision = safety_.Decide(t, OwnFix(pre, d), Velocity2(pre));
  d[kHeading] = decision.heading;
  d[kRange] = decision.range;
  avoided_.reset();
  if (decision.intruder >= 0) avoided_ = safety_.track(static_cast<std::size_t>(decision.intruder)).address();
  d[kAltitude] = pre[hd::kPositionIndex + 2];
  char text[128];
  std::snprintf(text, sizeof text, "safety on: intruder %06X, heading %.1f deg, range %.1f m",
                static_cast<unsigned>(avoided_.value_or(0)), decision.heading * 180.0 / 3.141592653589793,
                decision.range);
  Log(t, text);
  ActivationRecord record{t, avoided_.value_or(0), decision.heading,
                          decision.range, {}, 0.0, 0.0, 0.0, {}};
  if (decision.intruder >= 0) {
    const std::size_t i = static_cast<std::size_t>(decision.intruder);
    const safety::IntruderTrack& track = safety_.track(i);
    const reach::GuardedSet* set = safety_.guarded_set(i);
    const Eigen::Vector2d rel_v = Velocity2(pre) - track.velocity();
    const reach::EncounterFrame frame = reach::EncounterFrame::For(rel_v);
    const Eigen::Vector2d heli = track.PositionAt(t);
    for (const Eigen::Vector2d& p : set->polygon().rings().front()) {
      record.guarded_set.push_back(heli + frame.ToWorld(p));
    }
    record.set_speed = set->speed();
    record.confirmed_speed = safety_.confirmed_speed(i);
    record.relative = {OwnFix(pre, d) - heli, rel_v};
    const Eigen::Vector2d p = reach::GuardedSet::ToEncounter(record.relative);
    double lo = 0.0, hi = 0.0;
    if (set->polygon().VerticalExtent(p.x(), lo, hi)) record.depth = std::max(hi - p.y(), 0.0);
  }
  activations_.push_back(std::move(record));
  for (RunObserver* o : observers_) o->OnActivation(activations_.back());
  safety_.Freeze(avoided_ ? static_cast<std::int64_t>(*avoided_) : -1);
}

void HybridController::AddMode(const std::string& name, ControlLaw law, ModeHooks hooks) {
  if (sim_) throw std::logic_error("HybridController::AddMode('" + name + "'): after Start()");
  if (!law) throw std::invalid_argument("HybridController::AddMode('" + name + "'): empty control law");
  automaton_.AddMode(std::make_shared<PlantMode>(name, plant_, wind_.get()));
  laws_.push_back(std::move(law));
  hooks_.push_back(std::move(hooks));
}

void HybridController::AddTransition(automaton::Transition transition) {
  if (sim_) throw std::logic_error("HybridController::AddTransition('" + transition.name + "'): after Start()");
  user_transitions_.push_back(std::move(transition));
}

Eigen::Index HybridController::AddDiscrete(const std::string& name, Eigen::Index size, double initial) {
  if (sim_) throw std::logic_error("HybridController::AddDiscrete('" + name + "'): after Start()");
  if (size <= 0) {
    throw std::invalid_argument("HybridController::AddDiscrete('" + name + "'): size = " + std::to_string(size) +
                                " must be > 0");
  }
  const Eigen::Index first = kDiscreteSize + static_cast<Eigen::Index>(user_discrete_.size());
  for (Eigen::Index i = 0; i < size; ++i) user_discrete_.emplace_back(name, initial);
  return first;
}

ha::Transition HybridController::WithModeSemantics(ha::Transition tr) {
  // Resolved here, not in the reset: the names are checked by the automaton's Validate().
  const bool from_safety = tr.source == "safety", to_safety = tr.target == "safety";
  const bool to_position = tr.target == "position" && tr.source != "position";
  const ModeHooks* exit_hooks = nullptr;
  const ModeHooks* enter_hooks = nullptr;
  for (ha::ModeId id = 2; id < automaton_.mode_count(); ++id) {
    if (automaton_.mode(id).name() == tr.source) exit_hooks = &hooks_[id];
    if (automaton_.mode(id).name() == tr.target) enter_hooks = &hooks_[id];
  }
  tr.reset = [this, user = std::move(tr.reset), name = tr.name, from_safety, to_safety, to_position, exit_hooks,
              enter_hooks](double t, const ha::Vector& pre, ha::Vector& d, ha::Vector& post) {
    if (user) {
      user(t, pre, d, post);
    } else {
      post = pre;
    }
    const hd::QuadrotorState x = post;
    if (exit_hooks && exit_hooks->on_exit) exit_hooks->on_exit(t, x, controller_, d);
    if (from_safety && !to_safety) {
      safety_.Freeze(-1);
      avoided_.reset();
      Log(t, "safety off: by transition '" + name + "'");
    }
    if (to_position) {
      // Out of a maneuver as "clear" does (with the wind drag learned before it, for the
      // compensating maneuver); out of a user's mode with what the controller has learned.
      const Eigen::Vector2d learned = !from_safety ? controller_.disturbance_estimate()
                                      : params_.safety.compensate_drag ? Eigen::Vector2d(d.segment<2>(kWindDrag))
                                                                       : Eigen::Vector2d::Zero();
      controller_.Reset(x, learned);
    }
    if (to_safety) {
      if (!from_safety) d.segment<2>(kWindDrag) = controller_.disturbance_estimate();
      BeginManeuver(t, post, d);
    }
    if (enter_hooks && enter_hooks->on_enter) enter_hooks->on_enter(t, x, controller_, d);
  };
  return tr;
}

void HybridController::SetMotors(const dynamics::MotorCommand& command, automaton::Vector& d) {
  d.segment<4>(kMotors) = command.motor_speeds;
}

Eigen::Vector2d HybridController::OwnFix(const automaton::Vector& x, const automaton::Vector& d) {
  return x.segment<2>(hd::kPositionIndex) + d.segment<2>(kGpsError);
}

safety::PutOff HybridController::PutOffAt(const automaton::Vector& x, const automaton::Vector& d) const {
  // Until the next track check; two fixes differ by 6 sigma sqrt(2) at most, all but surely.
  return {OwnFix(x, d), params_.track_check_period, 6.0 * std::sqrt(2.0) * params_.gps_sigma};
}

void HybridController::Tick(double t, automaton::ModeId mode, const automaton::Vector& x, automaton::Vector& d) {
  const hd::QuadrotorState s = x;
  laws_[mode](t, s, controller_, d);
  if (ticks_++ % telemetry_every_ == 0 && !observers_.empty()) {
    const TelemetrySample sample{t, mode, controller_.output().attitude.angles, controller_.output().motors.applied[0]};
    for (RunObserver* o : observers_) o->OnTelemetry(sample);
  }
}

void HybridController::Log(double t, std::string text) {
  if (observers_.empty()) return;
  const LogEntry entry{t, std::move(text)};
  for (RunObserver* o : observers_) o->OnLog(entry);
}

void HybridController::AddObserver(RunObserver& observer) {
  observers_.push_back(&observer);
  if (sim_) sim_->AddObserver(observer);
}

ha::HybridAutomaton HybridController::BuildAutomaton() {
  ha::HybridAutomaton automaton = automaton_;
  for (const ha::Transition& tr : user_transitions_) automaton.AddTransition(WithModeSemantics(tr));
  return automaton;
}

std::vector<ha::ModeAwareUpdate> HybridController::PeriodicUpdates() {
  std::vector<ha::ModeAwareUpdate> updates;
  updates.push_back([this](double t, ha::ModeId, const ha::Vector& x, ha::Vector& dv) {
    dropped_.clear();
    safety_.DropStale(t, dropped_);
    safety_.Maintain(t, Velocity2(x), PutOffAt(x, dv));
    for (std::uint32_t a : dropped_) {
      char text[96];
      std::snprintf(text, sizeof text, "track %06X dropped: no report for %.1f s", a, params_.safety.track.stale_after);
      Log(t, text);
    }
  });
  // e_k = phi e_{k-1} + sigma sqrt(1 - phi^2) n_k keeps the variance sigma^2 at every fix.
  const double phi = params_.gps_correlation_time > 0.0
                         ? std::exp(-1.0 / (params_.gps_rate * params_.gps_correlation_time))
                         : 0.0;
  updates.push_back([this, phi](double, ha::ModeId, const ha::Vector&, ha::Vector& dv) {
    const double keep = gps_started_ ? phi : 0.0;
    const double fresh = params_.gps_sigma * std::sqrt(1.0 - keep * keep);
    dv[kGpsError] = keep * dv[kGpsError] + fresh * gps_noise_.Next();
    dv[kGpsError + 1] = keep * dv[kGpsError + 1] + fresh * gps_noise_.Next();
    gps_started_ = true;
  });
  updates.push_back([this](double t, ha::ModeId mode, const ha::Vector& x, ha::Vector& dv) { Tick(t, mode, x, dv); });
  return updates;
}

void HybridController::Start(const dynamics::QuadrotorState& x0, double t0) {
  ha::SimulatorOptions options;
  options.integrator = ha::SimulatorOptions::Integrator::kRk4;
  options.rk4_step = params_.step;
  options.record_steps = params_.record_steps;
  sim_ = std::make_unique<ha::Simulator>(BuildAutomaton(), options);
  for (RunObserver* o : observers_) sim_->AddObserver(*o);
  controller_.Reset(x0);
  ha::Vector d = ha::Vector::Zero(kDiscreteSize + static_cast<Eigen::Index>(user_discrete_.size()));
  avoided_.reset();
  for (std::size_t i = 0; i < user_discrete_.size(); ++i) d[kDiscreteSize + static_cast<Eigen::Index>(i)] = user_discrete_[i].second;
  gps_started_ = false;
  std::vector<ha::ModeAwareUpdate> updates = PeriodicUpdates();
  // In this order: PeriodicUpdates() and Rebind() in Clone() rely on it.
  sim_->AddPeriodicUpdate("tracks", params_.track_check_period, t0, std::move(updates[0]));
  sim_->AddPeriodicUpdate("gps", 1.0 / params_.gps_rate, t0, std::move(updates[1]));
  sim_->AddPeriodicUpdate("controller", controller_.period(), t0, std::move(updates[2]));
  sim_->Initialize("position", t0, x0, d);
}

void HybridController::Deliver(const dynamics::AdsbReport& report) {
  if (!sim_) throw std::logic_error("HybridController::Deliver: call Start() first");
  deliveries_.push_back({report, false});
  Schedule(deliveries_.size() - 1);
}

void HybridController::Schedule(std::size_t i) {
  sim_->ScheduleEvent("adsb", deliveries_[i].report.time_of_receipt,
                      [this, i](double, const ha::Vector& x, ha::Vector& dv) {
                        deliveries_[i].done = true;
                        safety_.OnReport(deliveries_[i].report, Velocity2(x), PutOffAt(x, dv));
                      });
}

std::unique_ptr<HybridController> HybridController::Clone() const {
  if (!sim_) throw std::logic_error("HybridController::Clone: call Start() first");
  auto c = std::make_unique<HybridController>(params_, waypoint_, wind_, setup_);
  if (!setup_) {
    for (ha::ModeId id = 2; id < automaton_.mode_count(); ++id) {
      c->AddMode(std::string(automaton_.mode(id).name()), laws_[id], hooks_[id]);
    }
    c->user_transitions_ = user_transitions_;
    c->user_discrete_ = user_discrete_;
  }
  c->controller_ = controller_;
  c->safety_ = safety_;
  c->gps_noise_ = gps_noise_;
  c->activations_ = activations_;
  c->ticks_ = ticks_;
  c->gps_started_ = gps_started_;
  c->avoided_ = avoided_;
  c->sim_ = std::make_unique<ha::Simulator>(*sim_);
  c->sim_->Rebind(c->BuildAutomaton(), c->PeriodicUpdates());
  c->deliveries_ = deliveries_;
  for (std::size_t i = 0; i < deliveries_.size(); ++i) {
    if (!deliveries_[i].done) c->Schedule(i);
  }
  return c;
}

void HybridController::ReserveUntil(double t) {
  if (!sim_) throw std::logic_error("HybridController::ReserveUntil: call Start() first");
  const double span = std::max(0.0, t - sim_->state().time);
  // One point per step, plus jumps and event points (a few per second).
  const auto points = static_cast<std::size_t>(span / params_.step) + 16 * static_cast<std::size_t>(span + 1.0);
  sim_->ReserveTrajectory(points, 12);
}

void HybridController::AdvanceTo(double t) {
  if (!sim_) throw std::logic_error("HybridController::AdvanceTo: call Start() first");
  sim_->AdvanceTo(t);
}

}  // namespace heliguard::sim
