// Transitions of a hybrid automaton: a guard (witness function), a reset, a priority, a kind.
#pragma once

#include <heliguard/automaton/discrete_state.h>
#include <heliguard/automaton/mode.h>

#include <functional>
#include <limits>
#include <string>

namespace heliguard::automaton {

/// Which sign change of a witness function triggers its transition. The two sides are
/// "positive" (g > 0) and "non-positive" (g <= 0), so a witness that reaches exactly zero has
/// crossed.
enum class TriggerDirection {
  kPositiveToNonPositive,  ///< g goes from > 0 to <= 0
  kNonPositiveToPositive,  ///< g goes from <= 0 to > 0
  kEither,                 ///< either of the two
};

/// A guard: a scalar function of the run whose sign change, in the given direction, is the
/// event. The simulator checks it at the end of every accepted step and localizes the crossing
/// on the step's dense output.
///
/// A crossing and back within one step (no sign change at the step's ends) is found only when
/// `max_rate` bounds |dg/dt| along every trajectory of the source mode: the simulator then
/// subdivides any step over which g could have reached the other side. Without a bound, cap
/// the step (SimulatorOptions::max_step, or the RK4 step) below the shortest excursion.
struct Witness {
  std::function<double(double t, const Vector& x, const DiscreteState& discrete)> function{};
  TriggerDirection direction = TriggerDirection::kPositiveToNonPositive;
  double max_rate = std::numeric_limits<double>::infinity();  ///< (unit of g)/s, > 0
  /// Edge semantics (false): the transition fires on a crossing in `direction`; a guard found
  /// already past it on entering the source mode waits until it has been back on its
  /// pre-crossing side (see Simulator). Level semantics (true): the transition also fires
  /// whenever its guard is found on the post-crossing side (g <= 0 for kPositiveToNonPositive,
  /// g > 0 for kNonPositiveToPositive) on entering the source mode, at the start of a run and
  /// after a discrete input: for a safety guard, whose condition must act even when it already
  /// holds as the mode is entered. Not with kEither (which has no post-crossing side).
  bool level = false;
};

/// How a transition is taken.
enum class TransitionKind {
  /// Fires at the guard's crossing, in its trigger direction.
  kUrgent,
  /// Never forced by its guard: it is taken only when the source mode's invariant is about to be
  /// violated and its guard is enabled there (g <= 0 for kPositiveToNonPositive, g > 0 for
  /// kNonPositiveToPositive, always for kEither). Among several, the highest priority wins.
  kPermissive,
};

/// Reset map applied at a jump: writes the target mode's state into `x_post` (already sized
/// to the target's state_size()) and may change the discrete state (its values and data). An
/// empty function is the identity (source and target must then have the same state size).
using ResetMap =
    std::function<void(double t, const Vector& x_pre, DiscreteState& discrete, Vector& x_post)>;

/// A transition from `source` to `target` (mode names).
struct Transition {
  // Every member has a default, so that designated initializers may leave any out (and
  // -Wmissing-field-initializers stays quiet for users who build with -Wextra).
  std::string name{};    ///< shown in errors and in the event log
  std::string source{};  ///< source mode name
  std::string target{};  ///< target mode name
  Witness guard{};
  ResetMap reset{};      ///< empty: identity
  int priority = 0;    ///< among simultaneous events the highest priority fires
  TransitionKind kind = TransitionKind::kUrgent;
};

}  // namespace heliguard::automaton
