// Typed errors of the hybrid engine: specification errors found before a run, run-time stops.
#pragma once

#include <stdexcept>
#include <string>

namespace heliguard::automaton {

/// A hybrid automaton that cannot run as specified. Thrown by HybridAutomaton::Validate() and by
/// Simulator::Initialize(); the message names the modes and transitions involved.
class SpecificationError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The automaton has no mode.
class EmptyAutomatonError : public SpecificationError {
 public:
  using SpecificationError::SpecificationError;
};

/// Two modes share a name, or a mode has no name or a non-positive state size.
class InvalidModeError : public SpecificationError {
 public:
  using SpecificationError::SpecificationError;
};

/// A transition names a source or target mode that the automaton does not have.
class UnknownModeError : public SpecificationError {
 public:
  UnknownModeError(const std::string& what, std::string transition, std::string mode)
      : SpecificationError(what), transition_(std::move(transition)), mode_(std::move(mode)) {}
  const std::string& transition() const { return transition_; }
  const std::string& mode() const { return mode_; }

 private:
  std::string transition_;
  std::string mode_;
};

/// A reset (the identity, or a user map at run time) produces a state whose size is not the
/// target mode's; or an initial state has the wrong size for its mode.
class StateSizeMismatchError : public SpecificationError {
 public:
  using SpecificationError::SpecificationError;
};

/// A transition without a guard function, or a witness with an invalid rate bound.
class InvalidTransitionError : public SpecificationError {
 public:
  using SpecificationError::SpecificationError;
};

/// The initial state is outside its mode's invariant.
class InvariantViolationError : public SpecificationError {
 public:
  using SpecificationError::SpecificationError;
};

/// During a run the state left its mode's invariant and no permissive transition was enabled.
class BlockedError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// More jumps than allowed within the Zeno window: the message names the time and the modes.
class ZenoError : public std::runtime_error {
 public:
  ZenoError(const std::string& what, double time) : std::runtime_error(what), time_(time) {}
  /// Time of the jump that exceeded the limit, s.
  double time() const { return time_; }

 private:
  double time_;
};

}  // namespace heliguard::automaton
