// A hybrid automaton: modes and the transitions between them, validated before it runs.
#pragma once

#include <heliguard/automaton/errors.h>
#include <heliguard/automaton/mode.h>
#include <heliguard/automaton/transition.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace heliguard::automaton {

/// Index of a mode in its automaton.
using ModeId = std::size_t;

/// A discrete input: may change the discrete state (not the continuous state); guards and the
/// invariant are re-evaluated right after it.
using DiscreteUpdate = std::function<void(double t, const Vector& x, DiscreteState& discrete)>;
/// A discrete input that also sees the current mode (a controller whose law depends on it).
using ModeAwareUpdate = std::function<void(double t, ModeId mode, const Vector& x, DiscreteState& discrete)>;

/// An input sampled by the system itself: every `period` s from `offset` s after the start of
/// a run (a controller with zero-order hold writes its held output into the discrete state; a
/// sensor its reading). Inputs due at the same time run in the order they were added.
struct PeriodicInput {
  std::string name{};
  double period = 0.0;  ///< s, finite and > 0
  double offset = 0.0;  ///< s after the run's start, finite and >= 0
  ModeAwareUpdate update{};
  /// A promise that the update changes nothing a guard or an invariant reads (only what the
  /// flow reads: a controller's held command). The simulator then does not evaluate them again
  /// after it, which would find each where the step left it.
  bool leaves_guards = false;
};

/// A description, built once and not changed by runs: modes, the transitions between them and
/// the periodic inputs. Modes are shared (const), so one mode object may serve several automata.
class HybridAutomaton {
 public:
  /// Adds a mode and returns its id. Throws InvalidModeError for a null mode, an empty or
  /// duplicate name, or a state size <= 0.
  ModeId AddMode(std::shared_ptr<const Mode> mode);
  /// Adds a transition. Its modes are resolved by Validate().
  void AddTransition(Transition transition);
  /// Adds a periodic input. Throws std::invalid_argument naming it for a period or offset out
  /// of range or an empty update.
  void AddPeriodicInput(PeriodicInput input);

  /// Throws EmptyAutomatonError, UnknownModeError, InvalidTransitionError or
  /// StateSizeMismatchError (an identity reset between modes of different sizes), each naming
  /// the modes and the transition involved.
  void Validate() const;

  std::size_t mode_count() const { return modes_.size(); }
  const Mode& mode(ModeId id) const { return *modes_.at(id); }
  /// Throws UnknownModeError if there is no such mode.
  ModeId FindMode(std::string_view name) const;
  const std::vector<Transition>& transitions() const { return transitions_; }
  const std::vector<PeriodicInput>& periodic_inputs() const { return periodic_; }
  /// The periodic input named `name`, to change before a simulator takes the automaton. Throws
  /// std::out_of_range if there is none.
  PeriodicInput& periodic_input(std::string_view name);

 private:
  std::vector<std::shared_ptr<const Mode>> modes_;
  std::vector<Transition> transitions_;
  std::vector<PeriodicInput> periodic_;
};

}  // namespace heliguard::automaton
