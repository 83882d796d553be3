// The hybrid simulator: stepping, event localization on dense output, jumps, discrete inputs.
#include <heliguard/automaton/simulator.h>

#include <heliguard/common/validate.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <optional>
#include <ostream>
#include <sstream>

namespace heliguard::automaton {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void RequirePositive(bool ok, const char* field, double value) {
  common::Require(ok, "SimulatorOptions", field, value, "> 0");
}

std::string Num(double v) {
  std::ostringstream out;
  out << std::setprecision(12) << v;
  return out.str();
}

}  // namespace

void SimulatorOptions::Validate() const {
  dormand_prince.Validate();
  RequirePositive(std::isfinite(rk4_step) && rk4_step > 0.0, "rk4_step", rk4_step);
  RequirePositive(std::isfinite(event_time_tolerance) && event_time_tolerance > 0.0,
                  "event_time_tolerance", event_time_tolerance);
  RequirePositive(zeno_max_jumps > 0, "zeno_max_jumps", zeno_max_jumps);
  RequirePositive(std::isfinite(zeno_window) && zeno_window > 0.0, "zeno_window", zeno_window);
}

// ---- Trajectory / EventLog ----------------------------------------------------------------

void Trajectory::Append(double t, ModeId mode, PointKind kind, const Vector& x) {
  time_.push_back(t);
  mode_.push_back(mode);
  kind_.push_back(kind);
  values_.insert(values_.end(), x.data(), x.data() + x.size());
  offset_.push_back(values_.size());
}

void Trajectory::Reserve(std::size_t points, std::size_t dimension) {
  time_.reserve(points);
  mode_.reserve(points);
  kind_.reserve(points);
  offset_.reserve(points + 1);
  values_.reserve(points * dimension);
}

void Trajectory::Clear() {
  time_.clear();
  mode_.clear();
  kind_.clear();
  values_.clear();
  offset_.assign(1, 0);
}

void EventLog::Append(double t, std::size_t transition, ModeId from, ModeId to, const Vector& pre,
                      const Vector& post) {
  time_.push_back(t);
  transition_.push_back(transition);
  from_.push_back(from);
  to_.push_back(to);
  pre_.Append(t, from, PointKind::kPreJump, pre);
  post_.Append(t, to, PointKind::kPostJump, post);
}

void EventLog::Clear() {
  time_.clear();
  transition_.clear();
  from_.clear();
  to_.clear();
  pre_.Clear();
  post_.Clear();
}

void InputLog::Append(double t, std::string name, ModeId mode, const Vector& x) {
  time_.push_back(t);
  name_.push_back(std::move(name));
  states_.Append(t, mode, PointKind::kInput, x);
}

void InputLog::Clear() {
  time_.clear();
  name_.clear();
  states_.Clear();
}

// ---- Simulator ----------------------------------------------------------------------------

struct Simulator::ModeData {
  const Mode* mode = nullptr;
  Eigen::Index size = 0;
  std::vector<std::size_t> urgent;      // transitions leaving this mode, urgent
  std::vector<std::size_t> permissive;  // transitions leaving this mode, permissive
  std::optional<DormandPrince54<Vector>> dp;
  std::optional<Rk4<Vector>> rk4;
  Vector x1, x_at, f0, f1, x_post;  // step end, interpolation scratch, Hermite slopes, reset out
  bool f0_valid = false;
  // Whether f1 is the flow at the step's end. It is made when the dense output first needs it:
  // a discrete input after the step (a controller tick) invalidates it unused otherwise.
  bool f1_valid = false;
};

Simulator::Simulator(HybridAutomaton automaton, SimulatorOptions options)
    : automaton_(std::move(automaton)), options_(options) {
  options_.Validate();
  automaton_.Validate();
  for (const PeriodicInput& p : automaton_.periodic_inputs()) {
    periodic_.push_back(Input{p.name, p.period, p.offset, p.offset, 0, p.update, p.leaves_guards});
  }
  std::size_t most_urgent = 0;
  for (ModeId id = 0; id < automaton_.mode_count(); ++id) {
    ModeData data;
    data.mode = &automaton_.mode(id);
    data.size = data.mode->state_size();
    const auto& trs = automaton_.transitions();
    for (std::size_t k = 0; k < trs.size(); ++k) {
      if (automaton_.FindMode(trs[k].source) != id) continue;
      (trs[k].kind == TransitionKind::kUrgent ? data.urgent : data.permissive).push_back(k);
    }
    most_urgent = std::max(most_urgent, data.urgent.size());
    if (options_.integrator == SimulatorOptions::Integrator::kDormandPrince) {
      data.dp.emplace(options_.dormand_prince, data.size);
    } else {
      data.rk4.emplace(data.size);
    }
    for (Vector* v : {&data.x1, &data.x_at, &data.f0, &data.f1, &data.x_post}) {
      v->setZero(data.size);
    }
    modes_.push_back(std::move(data));
  }
  for (const Transition& tr : automaton_.transitions()) target_of_.push_back(automaton_.FindMode(tr.target));
  candidates_.reserve(most_urgent + 1);
  guard_prev_.assign(most_urgent, 0.0);
  guard_armed_.assign(most_urgent, 0);
  guard_end_.assign(most_urgent, 0.0);
  recent_jumps_.assign(static_cast<std::size_t>(options_.zeno_max_jumps) + 1, -kInf);
}

Simulator::Simulator(const Simulator&) = default;

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

void Simulator::Initialize(std::string_view mode_name, double t0, const Vector& x0, const Vector& discrete,
                           std::any data) {
  const ModeId id = automaton_.FindMode(mode_name);
  const ModeData& m = modes_[id];
  if (!std::isfinite(t0)) {
    throw std::invalid_argument("Simulator::Initialize: t0 = " + Num(t0) + " s is not finite");
  }
  if (x0.size() != m.size) {
    throw StateSizeMismatchError("Simulator::Initialize: initial state for mode '" +
                                 std::string(mode_name) + "' has size " +
                                 std::to_string(x0.size()) + ", the mode's state size is " +
                                 std::to_string(m.size));
  }
  // Validate before touching the simulator, so that a failed Initialize() leaves it as it was.
  initialized_ = false;
  if (m.mode->has_invariant()) {
    const double inv = m.mode->Invariant(t0, x0, discrete);
    if (!(inv >= 0.0)) {
      throw InvariantViolationError("Simulator::Initialize: the initial state is outside the "
                                    "invariant of mode '" + std::string(mode_name) +
                                    "' (invariant = " + Num(inv) + " < 0)");
    }
  }
  state_ = HybridState{id, t0, 0, x0, DiscreteState(discrete, std::move(data))};
  discrete_scratch_ = state_.discrete;
  trajectory_.Clear();
  events_.Clear();
  inputs_.Clear();
  log_order_.clear();
  scheduled_.clear();
  std::fill(recent_jumps_.begin(), recent_jumps_.end(), -kInf);
  recent_next_ = 0;
  accepted_steps_ = rejected_steps_ = guard_evaluations_ = 0;
  for (Input& p : periodic_) {
    p.first = t0 + p.offset;
    p.count = 0;
  }
  h_ = 0.0;
  initialized_ = true;
  for (SimulatorObserver* o : observers_) o->OnStart(*this);
  Record(t0, id, PointKind::kInitial, state_.x);
  EnterMode(id, t0);
}

void Simulator::ScheduleEvent(std::string name, double time, DiscreteUpdate update) {
  if (!initialized_) {
    throw std::logic_error("Simulator::ScheduleEvent('" + name +
                           "'): events belong to a run: call Initialize() first");
  }
  if (!std::isfinite(time) || time < state_.time) {
    throw std::invalid_argument("Simulator::ScheduleEvent('" + name + "'): time = " + Num(time) +
                                " s is not finite or already past (now " + Num(state_.time) + " s)");
  }
  if (!update) throw std::invalid_argument("Simulator::ScheduleEvent('" + name + "'): empty update");
  scheduled_.emplace(time, Input{std::move(name), 0.0, 0.0, time, 0,
                                 [u = std::move(update)](double t, ModeId, const Vector& x, DiscreteState& d) {
                                   u(t, x, d);
                                 }});
}

void Simulator::RemoveObserver(const SimulatorObserver& observer) {
  std::erase(observers_, &observer);
}

void Simulator::Record(double t, ModeId mode, PointKind kind, const Vector& x, bool keep) {
  if (keep) trajectory_.Append(t, mode, kind, x);
  if (!observers_.empty()) ReportPoint(t, mode, kind, x);
}

void Simulator::ReportPoint(double t, ModeId mode, PointKind kind, const Vector& x) const {
  for (SimulatorObserver* o : observers_) o->OnPoint(t, mode, kind, x);
}

void Simulator::CheckInitialized() const {
  if (!initialized_) throw std::logic_error("Simulator: call Initialize() before AdvanceTo()");
}

double Simulator::NextInputTime() const {
  double next = scheduled_.empty() ? kInf : scheduled_.begin()->first;
  for (const Input& p : periodic_) {
    next = std::min(next, p.first + static_cast<double>(p.count) * p.period);
  }
  return next;
}

std::vector<Simulator::InputClock> Simulator::periodic_clocks() const {
  std::vector<InputClock> clocks;
  for (const Input& p : periodic_) clocks.push_back({p.name, p.first, p.period, p.count});
  return clocks;
}

std::vector<double> Simulator::scheduled_times() const {
  std::vector<double> times;
  for (const auto& [time, input] : scheduled_) times.push_back(time);
  return times;
}

void Simulator::AdvanceTo(double t_final) {
  CheckInitialized();
  if (!(t_final >= state_.time) || !std::isfinite(t_final)) {
    throw std::invalid_argument("Simulator::AdvanceTo: t_final = " + Num(t_final) +
                                " s must be finite and not before the current time " +
                                Num(state_.time) + " s");
  }
  for (;;) {
    if (level_pending_) {
      // Fire() re-enters EnterMode(), which sets or clears the next pending level transition.
      Fire(*level_pending_, state_.time, state_.x);
      continue;
    }
    const double t_input = NextInputTime();
    if (t_input <= state_.time) {
      ProcessInputsAt(state_.time);
      continue;
    }
    if (state_.time >= t_final) break;
    StepOnce(std::min(t_final, t_input));
  }
}

void Simulator::ProcessInputsAt(double t) {
  bool periodic = false, scheduled = false, guards_left = true;
  for (Input& p : periodic_) {
    while (p.first + static_cast<double>(p.count) * p.period <= t) {
      p.update(t, state_.mode, state_.x, state_.discrete);
      ++p.count;
      periodic = true;
      guards_left = guards_left && p.leaves_guards;
    }
  }
  while (!scheduled_.empty() && scheduled_.begin()->first <= t) {
    auto node = scheduled_.extract(scheduled_.begin());
    node.mapped().update(t, state_.mode, state_.x, state_.discrete);
    inputs_.Append(t, std::move(node.mapped().name), state_.mode, state_.x);
    log_order_.emplace_back(true, inputs_.size() - 1);
    scheduled = true;
  }
  if (!periodic && !scheduled) return;
  // A periodic input's point is kept like a step's (a 500 Hz controller ticks every step); a
  // scheduled input's, like a jump's, always.
  Record(t, state_.mode, PointKind::kInput, state_.x, scheduled || options_.record_steps);
  if (scheduled || !guards_left) {
    ReevaluateAfterDiscreteChange(t);
    return;
  }
  // Only the flow's inputs changed: forget its cached derivatives; every guard and the
  // invariant keep the values the step left (or the jump found).
  ModeData& m = modes_[state_.mode];
  if (m.dp) m.dp->Reset();
  m.f0_valid = false;
}

void Simulator::ReevaluateAfterDiscreteChange(double t) {
  ModeData& m = modes_[state_.mode];
  // The flow may depend on the discrete variables: forget cached derivatives.
  if (m.dp) m.dp->Reset();
  m.f0_valid = false;
  // A discrete change makes a guard jump: a crossing happens here, at t, with no localization.
  std::optional<std::size_t> fire;
  for (std::size_t i = 0; i < m.urgent.size(); ++i) {
    const double g = Evaluate({false, i}, t, state_.x);
    if (guard_armed_[i] && Crossed({false, i}, guard_prev_[i], g)) {
      const std::size_t k = m.urgent[i];
      if (!fire || automaton_.transitions()[k].priority > automaton_.transitions()[*fire].priority) {
        fire = k;
      }
    }
    guard_end_[i] = g;
  }
  if (fire) {
    Fire(*fire, t, state_.x);
    return;
  }
  for (std::size_t i = 0; i < m.urgent.size(); ++i) {
    guard_prev_[i] = guard_end_[i];
    if (!guard_armed_[i]) guard_armed_[i] = StrictlyPreCrossing(i, guard_end_[i]);
  }
  if (m.mode->has_invariant()) {
    const double inv = m.mode->Invariant(t, state_.x, state_.discrete);
    if (inv < 0.0) {
      FireAtInvariantBoundary(t, state_.x);
      return;
    }
    invariant_prev_ = inv;
  }
}

void Simulator::EnterMode(ModeId id, double t) {
  ModeData& m = modes_[id];
  if (m.dp) m.dp->Reset();
  m.f0_valid = false;
  const auto& trs = automaton_.transitions();
  level_pending_.reset();
  for (std::size_t i = 0; i < m.urgent.size(); ++i) {
    const double g = Evaluate({false, i}, t, state_.x);
    guard_prev_[i] = g;
    const Transition& tr = trs[m.urgent[i]];
    if (!tr.guard.level) {
      guard_armed_[i] = StrictlyPreCrossing(i, g);
      continue;
    }
    guard_armed_[i] = 1;
    if (PastCrossing(i, g) && (!level_pending_ || tr.priority > trs[*level_pending_].priority)) {
      level_pending_ = m.urgent[i];
    }
  }
  if (m.mode->has_invariant()) {
    invariant_prev_ = m.mode->Invariant(t, state_.x, state_.discrete);
    if (!(invariant_prev_ >= 0.0)) {
      throw BlockedError("Simulator: at t = " + Num(t) + " s mode '" + std::string(m.mode->name()) +
                         "' was entered outside its invariant (invariant = " +
                         Num(invariant_prev_) + ")");
    }
  }
}

// Re-arming rule (see the class comment): a guard arms only strictly on its pre-crossing side.
bool Simulator::StrictlyPreCrossing(std::size_t i, double g) const {
  const ModeData& m = modes_[state_.mode];
  switch (automaton_.transitions()[m.urgent[i]].guard.direction) {
    case TriggerDirection::kPositiveToNonPositive: return g > 0.0;
    case TriggerDirection::kNonPositiveToPositive: return g < 0.0;
    case TriggerDirection::kEither: return g != 0.0;
  }
  return false;
}

bool Simulator::PastCrossing(std::size_t i, double g) const {
  const ModeData& m = modes_[state_.mode];
  switch (automaton_.transitions()[m.urgent[i]].guard.direction) {
    case TriggerDirection::kPositiveToNonPositive: return g <= 0.0;
    case TriggerDirection::kNonPositiveToPositive: return g > 0.0;
    case TriggerDirection::kEither: return false;  // rejected for level guards by Validate()
  }
  return false;
}

// ---- one step -----------------------------------------------------------------------------

void Simulator::InterpolateStep(double t, Vector& out) {
  ModeData& m = modes_[state_.mode];
  if (m.dp) {
    m.dp->Interpolate(t, out);
    return;
  }
  if (!m.f1_valid) {
    m.mode->Flow(step_t1_, m.x1, state_.discrete, m.f1);
    m.f1_valid = true;
  }
  // Cubic Hermite on (x0, f0) at t0 and (x1, f1) at t1: third order, exact at both ends.
  const double h = step_t1_ - step_t0_;
  const double s = (t - step_t0_) / h;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  out = h00 * state_.x + (h10 * h) * m.f0 + h01 * m.x1 + (h11 * h) * m.f1;
}

double Simulator::Evaluate(WitnessRef w, double t, const Vector& x) {
  const ModeData& m = modes_[state_.mode];
  if (w.invariant) return m.mode->Invariant(t, x, state_.discrete);
  ++guard_evaluations_;
  return automaton_.transitions()[m.urgent[w.index]].guard.function(t, x, state_.discrete);
}

double Simulator::EvaluateInStep(WitnessRef w, double t) {
  ModeData& m = modes_[state_.mode];
  InterpolateStep(t, m.x_at);
  return Evaluate(w, t, m.x_at);
}

bool Simulator::Side(WitnessRef w, double g) const {
  return w.invariant ? g >= 0.0 : g > 0.0;
}

bool Simulator::Crossed(WitnessRef w, double g_prev, double g_now) const {
  if (w.invariant) return g_prev >= 0.0 && g_now < 0.0;
  const ModeData& m = modes_[state_.mode];
  switch (automaton_.transitions()[m.urgent[w.index]].guard.direction) {
    case TriggerDirection::kPositiveToNonPositive: return g_prev > 0.0 && g_now <= 0.0;
    case TriggerDirection::kNonPositiveToPositive: return g_prev <= 0.0 && g_now > 0.0;
    case TriggerDirection::kEither: return (g_prev > 0.0) != (g_now > 0.0);
  }
  return false;
}

// Searches [a, b], with ga and gb on the same side, for a sub-interval where the side changed,
// using the guard's rate bound L: over [a, b] the guard stays on its side if the tent bound
// (|ga| + |gb| - L (b - a)) / 2 is positive. Depth-first, left first, so the earliest is found.
bool Simulator::FindHidden(WitnessRef w, double a, double ga, double b, double gb, int depth,
                           double& lo, double& glo, double& hi, double& ghi) {
  const ModeData& m = modes_[state_.mode];
  const double rate = automaton_.transitions()[m.urgent[w.index]].guard.max_rate;
  if (0.5 * (std::abs(ga) + std::abs(gb) - rate * (b - a)) > 0.0) return false;
  if (b - a <= options_.event_time_tolerance || depth > 60) return false;
  const double mid = 0.5 * (a + b);
  const double gm = EvaluateInStep(w, mid);
  if (Side(w, gm) != Side(w, ga)) {
    lo = a, glo = ga, hi = mid, ghi = gm;
    return true;
  }
  return FindHidden(w, a, ga, mid, gm, depth + 1, lo, glo, hi, ghi) ||
         FindHidden(w, mid, gm, b, gb, depth + 1, lo, glo, hi, ghi);
}

// Illinois regula falsi on [a, b] with the witness on its pre side at a and past it at b.
// Returns the far end of the final bracket (width <= event_time_tolerance).
double Simulator::Localize(WitnessRef w, double a, double ga, double b, double gb, double& lo) {
  const bool pre = Side(w, ga);
  const double tol = std::max(options_.event_time_tolerance,
                              8.0 * std::numeric_limits<double>::epsilon() * std::abs(b));
  int retained = 0;  // +1: the last update moved a (b was kept), -1: it moved b
  double fa = ga, fb = gb;
  for (int iter = 0; iter < 200 && b - a > tol; ++iter) {
    double c = (fa != fb) ? b - fb * (b - a) / (fb - fa) : 0.5 * (a + b);
    // Keep c strictly inside, and bisect every fourth iteration to guarantee shrinkage.
    if (!(c > a && c < b) || iter % 4 == 3) c = 0.5 * (a + b);
    const double gc = EvaluateInStep(w, c);
    if (Side(w, gc) == pre) {
      a = c;
      fa = gc;
      if (retained == +1) fb *= 0.5;
      retained = +1;
    } else {
      b = c;
      fb = gc;
      if (retained == -1) fa *= 0.5;
      retained = -1;
    }
  }
  lo = a;
  return b;
}

// The earliest crossing in [a, b], where the witness is on its pre side at a and past it at b.
// Without a rate bound that is the crossing Illinois converges to (with several crossings in
// one step it may be a later one: cap the step). With a rate bound, the part before the found
// bracket is searched again with FindHidden until no earlier side change can exist.
double Simulator::EarliestCrossing(WitnessRef w, double a, double ga, double b, double gb) {
  double lo = a;
  double t = Localize(w, a, ga, b, gb, lo);
  const bool bounded = !w.invariant &&
                       std::isfinite(automaton_.transitions()[modes_[state_.mode].urgent[w.index]]
                                         .guard.max_rate);
  while (bounded && lo > a) {
    const double g_lo = EvaluateInStep(w, lo);
    double l2, gl2, h2, gh2;
    if (!FindHidden(w, a, ga, lo, g_lo, 0, l2, gl2, h2, gh2)) break;
    t = Localize(w, l2, gl2, h2, gh2, lo);
  }
  return t;
}

void Simulator::StepOnce(double t_stop) {
  ModeData& m = modes_[state_.mode];
  const Mode& mode = *m.mode;
  const Vector& discrete = state_.discrete;
  auto flow = [&mode, &discrete](double t, const Vector& x, Vector& xdot) {
    mode.Flow(t, x, discrete, xdot);
  };
  const double t0 = state_.time;
  double t1;
  if (m.dp) {
    if (!(h_ > 0.0)) h_ = m.dp->InitialStep(flow, t0, state_.x, t_stop - t0);
    for (;;) {
      const bool last = t0 + h_ >= t_stop;
      const double h = last ? t_stop - t0 : h_;
      const double floor = std::max(options_.dormand_prince.min_step,
                                    16.0 * std::numeric_limits<double>::epsilon() * std::abs(t0));
      if (h < floor && !last) {
        throw std::runtime_error("Simulator: step size " + Num(h) + " s fell below min_step at t = " +
                                 Num(t0) + " s in mode '" + std::string(mode.name()) + "'");
      }
      m.x1 = state_.x;
      const DormandPrinceStepResult r = m.dp->TryStep(flow, t0, h, m.x1);
      if (r.accepted) {
        t1 = last ? t_stop : t0 + h;
        if (!last || r.next_step > h_) h_ = r.next_step;
        break;
      }
      ++rejected_steps_;
      h_ = r.next_step;
    }
  } else {
    // Snap to t_stop when a full step would land within a few ulps of it, so that accumulated
    // rounding never leaves a sliver step.
    const bool last =
        t0 + options_.rk4_step >= t_stop - 8.0 * std::numeric_limits<double>::epsilon() * std::abs(t_stop);
    const double h = last ? t_stop - t0 : options_.rk4_step;
    if (!m.f0_valid) flow(t0, state_.x, m.f0);
    m.x1 = state_.x;
    m.rk4->Step(flow, t0, h, m.x1, m.f0);
    t1 = last ? t_stop : t0 + h;
    m.f1_valid = false;
  }
  step_t0_ = t0;
  step_t1_ = t1;
  ++accepted_steps_;

  // Witnesses over [t0, t1]: collect every crossing, then pick.
  candidates_.clear();
  const auto& trs = automaton_.transitions();
  for (std::size_t i = 0; i < m.urgent.size(); ++i) {
    const WitnessRef w{false, i};
    const Transition& tr = trs[m.urgent[i]];
    const double g1 = Evaluate(w, t1, m.x1);
    guard_end_[i] = g1;
    if (!guard_armed_[i]) {
      // Disarmed since the last jump: it may have armed and crossed inside this very step (a
      // ball leaving the floor and landing again within one step). Look at a few interior
      // points of the dense output for the first one strictly on the pre-crossing side.
      if (StrictlyPreCrossing(i, g1)) continue;
      constexpr int kProbes = 4;
      for (int p = 1; p <= kProbes; ++p) {
        const double tp = t0 + (t1 - t0) * p / (kProbes + 1);
        const double gp = EvaluateInStep(w, tp);
        if (!StrictlyPreCrossing(i, gp)) continue;
        if (Crossed(w, gp, g1)) {
          candidates_.push_back({EarliestCrossing(w, tp, gp, t1, g1), tr.priority, m.urgent[i], false});
        }
        break;
      }
      continue;
    }
    double lo = t0, glo = guard_prev_[i], hi = t1, ghi = g1;
    bool bracketed = Crossed(w, guard_prev_[i], g1);
    if (!bracketed && std::isfinite(tr.guard.max_rate)) {
      bracketed = FindHidden(w, t0, guard_prev_[i], t1, g1, 0, lo, glo, hi, ghi) &&
                  Crossed(w, glo, ghi);
    }
    if (bracketed) {
      candidates_.push_back({EarliestCrossing(w, lo, glo, hi, ghi), tr.priority, m.urgent[i], false});
    }
  }
  double inv1 = 0.0;
  if (mode.has_invariant()) {
    const WitnessRef w{true, 0};
    inv1 = Evaluate(w, t1, m.x1);
    if (Crossed(w, invariant_prev_, inv1)) {
      candidates_.push_back({EarliestCrossing(w, t0, invariant_prev_, t1, inv1),
                             std::numeric_limits<int>::min(), trs.size(), true});
    }
  }

  if (!candidates_.empty()) {
    // Two passes: the earliest time, then among the crossings within the tolerance of it the
    // highest priority (the invariant last), then the first declared.
    double earliest = kInf;
    for (const Candidate& c : candidates_) earliest = std::min(earliest, c.time);
    const Candidate* best = nullptr;
    for (const Candidate& c : candidates_) {
      if (c.time > earliest + options_.event_time_tolerance) continue;
      const bool better = !best || (best->invariant && !c.invariant) ||
                          (c.invariant == best->invariant &&
                           (c.priority > best->priority ||
                            (c.priority == best->priority && c.order < best->order)));
      if (better) best = &c;
    }
    const Candidate chosen = *best;
    InterpolateStep(chosen.time, m.x_at);
    if (chosen.invariant) {
      FireAtInvariantBoundary(chosen.time, m.x_at);
    } else {
      Fire(chosen.order, chosen.time, m.x_at);
    }
    return;
  }

  // No event: commit the step.
  state_.time = t1;
  std::swap(state_.x, m.x1);  // same size: the buffers trade places, nothing is allocated
  if (m.rk4) {
    std::swap(m.f0, m.f1);
    m.f0_valid = m.f1_valid;
  }
  for (std::size_t i = 0; i < m.urgent.size(); ++i) {
    const double g = guard_end_[i];
    guard_prev_[i] = g;
    if (!guard_armed_[i]) guard_armed_[i] = StrictlyPreCrossing(i, g);
  }
  invariant_prev_ = inv1;
  Record(t1, state_.mode, PointKind::kStep, state_.x, options_.record_steps);
}

// ---- jumps --------------------------------------------------------------------------------

void Simulator::FireAtInvariantBoundary(double t, const Vector& x) {
  const ModeData& m = modes_[state_.mode];
  const auto& trs = automaton_.transitions();
  std::optional<std::size_t> choice;
  for (std::size_t k : m.permissive) {
    const Witness& g = trs[k].guard;
    const double value = g.function(t, x, state_.discrete);
    ++guard_evaluations_;
    const bool enabled = g.direction == TriggerDirection::kEither ||
                         (g.direction == TriggerDirection::kPositiveToNonPositive && value <= 0.0) ||
                         (g.direction == TriggerDirection::kNonPositiveToPositive && value > 0.0);
    if (enabled && (!choice || trs[k].priority > trs[*choice].priority)) choice = k;
  }
  if (!choice) {
    throw BlockedError("Simulator: at t = " + Num(t) + " s the state leaves the invariant of mode '" +
                       std::string(m.mode->name()) + "' and no permissive transition is enabled");
  }
  Fire(*choice, t, x);
}

void Simulator::Fire(std::size_t k, double t, const Vector& x_pre) {
  const Transition& tr = automaton_.transitions()[k];
  const ModeId from = state_.mode;
  const ModeId to = target_of_[k];
  ModeData& target = modes_[to];
  // The reset works on copies: if it throws, the simulator is left as it was before the jump.
  if (tr.reset) {
    discrete_scratch_ = state_.discrete;
    target.x_post.setZero(target.size);
    tr.reset(t, x_pre, discrete_scratch_, target.x_post);
    if (target.x_post.size() != target.size) {
      throw StateSizeMismatchError("Simulator: the reset of transition '" + tr.name + "' (" +
                                   tr.source + " -> " + tr.target + ") produced a state of size " +
                                   std::to_string(target.x_post.size()) + ", mode '" + tr.target +
                                   "' has state size " + std::to_string(target.size));
    }
    std::swap(state_.discrete, discrete_scratch_);
  } else {
    target.x_post = x_pre;
  }
  Record(t, from, PointKind::kPreJump, x_pre);
  events_.Append(t, k, from, to, x_pre, target.x_post);
  log_order_.emplace_back(false, events_.size() - 1);
  state_.mode = to;
  state_.time = t;
  state_.x = target.x_post;
  ++state_.jumps;
  // A jump is a discontinuity: let the adaptive integrator pick its first step afresh
  // (Hairer's heuristic), small enough for the re-armed guards to be seen again.
  h_ = 0.0;
  Record(t, to, PointKind::kPostJump, state_.x);
  for (SimulatorObserver* o : observers_) o->OnJump(t, k, from, to);
  // Enter first, so that after a ZenoError the simulator is consistent (in the target mode).
  EnterMode(to, t);
  CheckZeno(t, k);
}

void Simulator::CheckZeno(double t, std::size_t k) {
  // recent_jumps_ holds the last N+1 jump times; the oldest is overwritten next.
  const std::size_t n = recent_jumps_.size();
  recent_jumps_[recent_next_] = t;
  recent_next_ = (recent_next_ + 1) % n;
  const double oldest = recent_jumps_[recent_next_ % n];
  if (t - oldest <= options_.zeno_window) {
    const Transition& tr = automaton_.transitions()[k];
    throw ZenoError("Simulator: Zeno behaviour at t = " + Num(t) + " s: " + std::to_string(n) +
                        " jumps within " + Num(t - oldest) + " s (limit: more than " +
                        std::to_string(options_.zeno_max_jumps) + " within " +
                        Num(options_.zeno_window) + " s), last by transition '" + tr.name +
                        "' from mode '" + tr.source + "' to mode '" + tr.target + "'",
                    t);
  }
}

// ---- CSV ------------------------------------------------------------------------------------

namespace {

const char* KindName(PointKind k) {
  switch (k) {
    case PointKind::kInitial: return "initial";
    case PointKind::kStep: return "step";
    case PointKind::kPreJump: return "pre_jump";
    case PointKind::kPostJump: return "post_jump";
    case PointKind::kInput: return "input";
  }
  return "?";
}

void WriteState(std::ostream& out, const Eigen::Map<const Vector>& x, char sep) {
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (i > 0) out << sep;
    out << x[i];
  }
}

}  // namespace

void Simulator::WriteTrajectoryCsv(std::ostream& out) const {
  Eigen::Index width = 0;
  for (const ModeData& m : modes_) width = std::max(width, m.size);
  const auto precision = out.precision(17);
  out << "t_s,mode,kind";
  for (Eigen::Index i = 0; i < width; ++i) out << ",x" << i;
  out << '\n';
  for (std::size_t p = 0; p < trajectory_.size(); ++p) {
    const auto x = trajectory_.state(p);
    out << trajectory_.time(p) << ',' << automaton_.mode(trajectory_.mode(p)).name() << ','
        << KindName(trajectory_.kind(p));
    for (Eigen::Index i = 0; i < width; ++i) {
      out << ',';
      if (i < x.size()) out << x[i];
    }
    out << '\n';
  }
  out.precision(precision);
}

void Simulator::WriteEventsCsv(std::ostream& out) const {
  const auto precision = out.precision(17);
  out << "t_s,kind,name,from,to,pre_state,post_state\n";
  for (const auto& [input, i] : log_order_) {
    if (input) {
      const std::string_view mode = automaton_.mode(inputs_.mode(i)).name();
      out << inputs_.time(i) << ",input," << inputs_.name(i) << ',' << mode << ',' << mode << ',';
      WriteState(out, inputs_.state(i), ' ');
      out << ',';
      WriteState(out, inputs_.state(i), ' ');
    } else {
      out << events_.time(i) << ",jump," << TransitionName(i) << ',' << automaton_.mode(events_.from(i)).name() << ','
          << automaton_.mode(events_.to(i)).name() << ',';
      WriteState(out, events_.pre_state(i), ' ');
      out << ',';
      WriteState(out, events_.post_state(i), ' ');
    }
    out << '\n';
  }
  out.precision(precision);
}

}  // namespace heliguard::automaton
