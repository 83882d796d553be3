// A hybrid automaton: modes and the transitions between them, validated before it runs.
#pragma once

#include <heliguard/automaton/errors.h>
#include <heliguard/automaton/mode.h>
#include <heliguard/automaton/transition.h>

#include <cstddef>
#include <memory>
#include <string_view>
#include <vector>

namespace heliguard::automaton {

/// Index of a mode in its automaton.
using ModeId = std::size_t;

/// A description, built once and not changed by runs. Modes are shared (const), so one mode
/// object may serve several automata.
class HybridAutomaton {
 public:
  /// Adds a mode and returns its id. Throws InvalidModeError for a null mode, an empty or
  /// duplicate name, or a state size <= 0.
  ModeId AddMode(std::shared_ptr<const Mode> mode);
  /// Adds a transition. Its modes are resolved by Validate().
  void AddTransition(Transition transition);

  /// Throws EmptyAutomatonError, UnknownModeError, InvalidTransitionError or
  /// StateSizeMismatchError (an identity reset between modes of different sizes), each naming
  /// the modes and the transition involved.
  void Validate() const;

  std::size_t mode_count() const { return modes_.size(); }
  const Mode& mode(ModeId id) const { return *modes_.at(id); }
  /// Throws UnknownModeError if there is no such mode.
  ModeId FindMode(std::string_view name) const;
  const std::vector<Transition>& transitions() const { return transitions_; }

 private:
  std::vector<std::shared_ptr<const Mode>> modes_;
  std::vector<Transition> transitions_;
};

}  // namespace heliguard::automaton
