// The hybrid simulator: integrates the current mode, localizes guard crossings on the dense
// output, fires transitions, applies discrete inputs, and records what happened.
#pragma once

#include <heliguard/automaton/dormand_prince.h>
#include <heliguard/automaton/discrete_state.h>
#include <heliguard/automaton/hybrid_automaton.h>
#include <heliguard/automaton/rk4.h>

#include <Eigen/Core>

#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::automaton {

/// How the simulator integrates and localizes.
struct SimulatorOptions {
  enum class Integrator {
    kDormandPrince,  ///< adaptive 5(4); events located on its 4th-order continuous extension
    kRk4,            ///< fixed step rk4_step; events located on the cubic Hermite interpolant
  };
  Integrator integrator = Integrator::kDormandPrince;
  DormandPrinceOptions dormand_prince;  ///< tolerances and step limits (max_step caps steps)
  double rk4_step = 1e-3;               ///< s, > 0
  double event_time_tolerance = 1e-9;   ///< width of the bracket a crossing is localized to, s
  /// Zeno protection: more than zeno_max_jumps jumps within zeno_window seconds stops the run
  /// with ZenoError. The defaults allow 10 jumps in 1 ms: with the 1e-9 s localization, a Zeno
  /// accumulation is caught long before its inter-jump times fall below the resolution.
  int zeno_max_jumps = 10;
  double zeno_window = 1e-3;  ///< s, > 0
  /// A trajectory point per accepted step and per periodic input (jumps and scheduled inputs
  /// are always kept; observers see every point either way).
  bool record_steps = true;

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// What the simulator owns: the run's changing values.
struct HybridState {
  ModeId mode = 0;
  double time = 0.0;  ///< s
  long jumps = 0;
  Vector x;                ///< continuous state of `mode`
  DiscreteState discrete;  ///< discrete variables and the run's data
};

/// Why a trajectory point was recorded.
enum class PointKind { kInitial, kStep, kPreJump, kPostJump, kInput };

/// Time, mode and state at each accepted step and on both sides of each jump. Stored flat
/// (no allocation per point beyond the vectors' amortized growth).
class Trajectory {
 public:
  std::size_t size() const { return time_.size(); }
  double time(std::size_t i) const { return time_[i]; }
  ModeId mode(std::size_t i) const { return mode_[i]; }
  PointKind kind(std::size_t i) const { return kind_[i]; }
  Eigen::Map<const Vector> state(std::size_t i) const {
    return {values_.data() + offset_[i], static_cast<Eigen::Index>(offset_[i + 1] - offset_[i])};
  }

  void Append(double t, ModeId mode, PointKind kind, const Vector& x);
  void Clear();
  /// Makes room for `points` points of `dimension` values, so that a run of known length
  /// appends without reallocating.
  void Reserve(std::size_t points, std::size_t dimension);

 private:
  std::vector<double> time_;
  std::vector<ModeId> mode_;
  std::vector<PointKind> kind_;
  std::vector<double> values_;
  std::vector<std::size_t> offset_{0};
};

/// One fired transition: time, which transition, and the states before and after the reset.
class EventLog {
 public:
  std::size_t size() const { return time_.size(); }
  double time(std::size_t i) const { return time_[i]; }
  std::size_t transition(std::size_t i) const { return transition_[i]; }
  ModeId from(std::size_t i) const { return from_[i]; }
  ModeId to(std::size_t i) const { return to_[i]; }
  Eigen::Map<const Vector> pre_state(std::size_t i) const { return pre_.state(i); }
  Eigen::Map<const Vector> post_state(std::size_t i) const { return post_.state(i); }

  void Append(double t, std::size_t transition, ModeId from, ModeId to, const Vector& pre,
              const Vector& post);
  void Clear();

 private:
  std::vector<double> time_;
  std::vector<std::size_t> transition_;
  std::vector<ModeId> from_, to_;
  Trajectory pre_, post_;  // reused for their flat storage
};

/// The scheduled (one-off) inputs as they were applied: time, name and the mode they found.
/// Periodic inputs are not logged (a 500 Hz controller would swamp it).
class InputLog {
 public:
  std::size_t size() const { return time_.size(); }
  double time(std::size_t i) const { return time_[i]; }
  const std::string& name(std::size_t i) const { return name_[i]; }
  ModeId mode(std::size_t i) const { return states_.mode(i); }
  Eigen::Map<const Vector> state(std::size_t i) const { return states_.state(i); }  ///< after the input

  void Append(double t, std::string name, ModeId mode, const Vector& x);
  void Clear();

 private:
  std::vector<double> time_;
  std::vector<std::string> name_;
  Trajectory states_;  // reused for its flat storage
};

class Simulator;

/// What a Simulator reports as it runs, to whatever records or forwards it (files, telemetry, a
/// live display). Called on the simulating thread, in time order; every method does nothing
/// unless overridden. An observer is not owned: it must outlive its simulator or be removed.
class SimulatorObserver {
 public:
  virtual ~SimulatorObserver() = default;
  /// At Initialize(), before the initial point (for the automaton's mode and transition names).
  virtual void OnStart(const Simulator& /*simulator*/) {}
  /// Every point of the run as Simulator::trajectory() has it, in the same order (the steps too,
  /// whether or not SimulatorOptions::record_steps keeps them): time (s), mode, kind and the
  /// continuous state.
  virtual void OnPoint(double /*t*/, ModeId /*mode*/, PointKind /*kind*/, const Vector& /*x*/) {}
  /// Every fired transition (its index in the automaton), after its pre- and post-jump points.
  virtual void OnJump(double /*t*/, std::size_t /*transition*/, ModeId /*from*/, ModeId /*to*/) {}
};

/// Runs a HybridAutomaton (copied at construction; its modes are shared).
///
/// Each AdvanceTo() integrates the current mode step by step. Steps never cross the time of a
/// discrete input. After every accepted step each armed guard of the mode's urgent transitions
/// (and the mode's invariant) is evaluated at the step's end; a sign change in the trigger
/// direction, or a possible hidden one for a guard with a rate bound, is localized on the step's
/// dense output by the Illinois variant of regula falsi to a bracket of event_time_tolerance;
/// the event time is the bracket's far end, where the guard has crossed. The earliest event
/// fires (within the tolerance, the highest priority, then the first declared); the state at
/// the event comes from the dense output, never from re-integration.
///
/// Re-arming: when a mode is entered (and at the start) a guard is armed only if it is strictly
/// on its pre-crossing side (g > 0 for kPositiveToNonPositive, g < 0 for
/// kNonPositiveToPositive, g != 0 for kEither); otherwise it arms at the first step end where
/// it is (while disarmed, four interior points of each step's dense output are also probed, so
/// that arming and crossing within one step is seen). So a reset that leaves a guard at zero
/// does not fire it again at once. A level guard (Witness::level) is always armed: found on its
/// post-crossing side on entering its source mode (after a jump, or at Initialize()), its
/// transition fires at that instant, before any input due then (the highest priority, then the
/// first declared, among several); after a discrete input it fires like an armed edge guard. A
/// cycle of level guards that hold at once is caught as Zeno behaviour. After every jump the
/// adaptive step restarts from Hairer's starting-step heuristic.
class Simulator {
 public:
  /// Validates the automaton and options (throws SpecificationError / std::invalid_argument).
  explicit Simulator(HybridAutomaton automaton, SimulatorOptions options = {});
  ~Simulator();
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;
  /// A copy of the run at this instant: both continue identically. Everything that changes
  /// during a run is the simulator's (mode, time, continuous and discrete state with its data,
  /// inputs to come, trajectory, logs); the copy shares the automaton, whose modes, guards,
  /// resets and inputs must therefore keep no run state of their own (keep it in
  /// DiscreteState::data()). The copy reports to no observer (a branch of a run is not the run
  /// its observers follow).
  Simulator(const Simulator& other);
  Simulator& operator=(const Simulator&) = delete;

  /// Starts a run in mode `mode` at time `t0` (s) with discrete variables `discrete` and the
  /// run's `data` (DiscreteState); the automaton's periodic inputs run from t0 + offset. Throws
  /// UnknownModeError, StateSizeMismatchError (x0 of the wrong size) or InvariantViolationError
  /// (x0 outside the mode's invariant). Clears the trajectory and the logs.
  void Initialize(std::string_view mode, double t0, const Vector& x0, const Vector& discrete = Vector(),
                  std::any data = {});

  /// A time-stamped discrete input (e.g. an ADS-B report arriving at `time`). Events at the same
  /// time run in the order they were scheduled. Events belong to a run: schedule them after
  /// Initialize() (which clears them); before it, or at a time already past, throws.
  void ScheduleEvent(std::string name, double time, DiscreteUpdate update);

  /// Reports the run to `observer` from now on (an observer added twice reports twice).
  void AddObserver(SimulatorObserver& observer) { observers_.push_back(&observer); }
  /// Stops reporting to `observer`.
  void RemoveObserver(const SimulatorObserver& observer);

  /// Runs until `t_final` (s). Throws ZenoError, BlockedError, or the errors of user functions.
  /// After a ZenoError or a BlockedError the state is the one just after the offending jump (or
  /// at the invariant's boundary); a reset that throws leaves the simulator as before the jump.
  /// A crossing of the flow that coincides with the time of a discrete input fires before the
  /// input is applied; crossings are compared for ties only within the step they are found in.
  void AdvanceTo(double t_final);

  const HybridState& state() const { return state_; }
  /// The run's data (DiscreteState::data()), for the object that owns the run: to point a copy
  /// of the run at resources of its own (its observers, say). Not an input: nothing re-evaluates
  /// the guards after a change made here.
  std::any& data() { return state_.discrete.data(); }
  const HybridAutomaton& automaton() const { return automaton_; }
  const SimulatorOptions& options() const { return options_; }
  const Trajectory& trajectory() const { return trajectory_; }
  /// Trajectory::Reserve on the run's trajectory.
  void ReserveTrajectory(std::size_t points, std::size_t dimension) { trajectory_.Reserve(points, dimension); }
  const EventLog& events() const { return events_; }
  const InputLog& inputs() const { return inputs_; }
  /// The name of the transition of jump `i` of events().
  const std::string& TransitionName(std::size_t i) const { return automaton_.transitions()[events_.transition(i)].name; }
  /// When a periodic input fires next: at first + count * period (s), count = next_count, next_count + 1, ...
  struct InputClock {
    std::string_view name;
    double first = 0.0;
    double period = 0.0;
    long next_count = 0;
  };
  /// The periodic inputs' clocks, in declaration order, and the times of the scheduled inputs to
  /// come, in time order: for a caller that carries the flow of a run on by itself (where no
  /// guard can fire and no input changes the flow's state) and must stop where AdvanceTo() would,
  /// to step as it does.
  std::vector<InputClock> periodic_clocks() const;
  std::vector<double> scheduled_times() const;
  long accepted_steps() const { return accepted_steps_; }
  long rejected_steps() const { return rejected_steps_; }
  long guard_evaluations() const { return guard_evaluations_; }

  /// CSV with header `t_s,mode,kind,x0,x1,...` (full precision, one row per trajectory point).
  void WriteTrajectoryCsv(std::ostream& out) const;
  /// CSV with header `t_s,kind,name,from,to,pre_state,post_state`, in time order (a jump before
  /// an input at the same time when the jump came first): kind "jump" with the transition's
  /// name, or "input" with the scheduled input's name (from = to = the mode it found,
  /// pre_state = post_state = the state then); states space-separated.
  void WriteEventsCsv(std::ostream& out) const;

 private:
  struct ModeData;
  struct Input {
    std::string name;
    double period = 0.0;  // 0 for a one-off event
    double offset = 0.0;  // periodic: after the run's start
    double first = 0.0;   // the first sample's time (the run's start plus the offset)
    long count = 0;       // periodic: how many have run
    ModeAwareUpdate update;
    bool leaves_guards = false;  // PeriodicInput::leaves_guards
  };

  struct Candidate {
    double time = 0.0;
    int priority = 0;
    std::size_t order = 0;  // transition index, or past-the-end for the invariant
    bool invariant = false;
  };
  // A witness of the current mode: the guard of urgent transition `index` (position in
  // ModeData::urgent), or the mode's invariant.
  struct WitnessRef {
    bool invariant = false;
    std::size_t index = 0;
  };

  void CheckInitialized() const;
  // Appends a point to the trajectory (unless `keep` is false) and reports it to the observers.
  void Record(double t, ModeId mode, PointKind kind, const Vector& x, bool keep = true);
  // Out of line, so that a run without observers pays one test per point.
  [[gnu::noinline]] void ReportPoint(double t, ModeId mode, PointKind kind, const Vector& x) const;
  double NextInputTime() const;
  void ProcessInputsAt(double t);
  void StepOnce(double t_stop);
  void EnterMode(ModeId mode, double t);
  void Fire(std::size_t transition, double t, const Vector& x_pre);
  void FireAtInvariantBoundary(double t, const Vector& x);
  void ReevaluateAfterDiscreteChange(double t);
  bool StrictlyPreCrossing(std::size_t urgent_index, double g) const;
  bool PastCrossing(std::size_t urgent_index, double g) const;
  void CheckZeno(double t, std::size_t transition);
  void InterpolateStep(double t, Vector& out);
  double Evaluate(WitnessRef w, double t, const Vector& x);
  double EvaluateInStep(WitnessRef w, double t);
  bool Side(WitnessRef w, double g) const;
  bool Crossed(WitnessRef w, double g_prev, double g_now) const;
  bool FindHidden(WitnessRef w, double a, double ga, double b, double gb, int depth, double& lo,
                  double& glo, double& hi, double& ghi);
  double Localize(WitnessRef w, double a, double ga, double b, double gb, double& lo);
  double EarliestCrossing(WitnessRef w, double a, double ga, double b, double gb);

  HybridAutomaton automaton_;
  SimulatorOptions options_;
  std::vector<ModeData> modes_;  // by mode id; each points at its mode, shared with copies
  HybridState state_;
  bool initialized_ = false;
  double h_ = 0.0;  // proposed adaptive step
  double step_t0_ = 0.0, step_t1_ = 0.0;  // the step whose dense output is current

  std::vector<Input> periodic_;
  std::multimap<double, Input> scheduled_;

  // Witness state of the current mode, indexed like ModeData::urgent / permissive.
  std::vector<double> guard_prev_;
  std::vector<char> guard_armed_;
  std::vector<double> guard_end_;
  double invariant_prev_ = 0.0;
  // A level guard found past its crossing on entering the mode: its transition fires next.
  std::optional<std::size_t> level_pending_;
  std::vector<ModeId> target_of_;      // target mode of each transition
  // Events found in the current step: reserved for every urgent transition of a mode, and its
  // copies keep that capacity, so that a step (of a copied run too) never allocates.
  struct Candidates : std::vector<Candidate> {
    Candidates() = default;
    Candidates(const Candidates& o) : std::vector<Candidate>() {
      reserve(o.capacity());
      assign(o.begin(), o.end());
    }
    Candidates(Candidates&&) noexcept = default;
    Candidates& operator=(Candidates&&) noexcept = default;
    Candidates& operator=(const Candidates&) = delete;
  };
  Candidates candidates_;
  DiscreteState discrete_scratch_;  // a reset works on this copy until it succeeds
  std::vector<double> recent_jumps_;  // ring buffer for Zeno detection
  std::size_t recent_next_ = 0;

  // Observers: not copied with the run.
  struct Observers : std::vector<SimulatorObserver*> {
    Observers() = default;
    Observers(const Observers&) : std::vector<SimulatorObserver*>() {}
    Observers(Observers&&) noexcept = default;
    Observers& operator=(Observers&&) noexcept = default;
    Observers& operator=(const Observers&) = delete;
  };
  Observers observers_;

  Trajectory trajectory_;
  EventLog events_;
  InputLog inputs_;
  std::vector<std::pair<bool, std::size_t>> log_order_;  // (input?, index): jumps and inputs as they came
  long accepted_steps_ = 0;
  long rejected_steps_ = 0;
  long guard_evaluations_ = 0;
};

}  // namespace heliguard::automaton
