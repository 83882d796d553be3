// Construction and validation of hybrid automata.
#include <heliguard/automaton/hybrid_automaton.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace heliguard::automaton {

ModeId HybridAutomaton::AddMode(std::shared_ptr<const Mode> mode) {
  if (!mode) throw InvalidModeError("HybridAutomaton::AddMode: null mode");
  const std::string name(mode->name());
  if (name.empty()) throw InvalidModeError("HybridAutomaton::AddMode: a mode has an empty name");
  for (const auto& m : modes_) {
    if (m->name() == name) {
      throw InvalidModeError("HybridAutomaton::AddMode: mode '" + name + "' is already defined");
    }
  }
  if (mode->state_size() <= 0) {
    throw InvalidModeError("HybridAutomaton::AddMode: mode '" + name + "' has state size " +
                           std::to_string(mode->state_size()) + ", must be > 0");
  }
  modes_.push_back(std::move(mode));
  return modes_.size() - 1;
}

void HybridAutomaton::AddTransition(Transition transition) {
  transitions_.push_back(std::move(transition));
}

void HybridAutomaton::AddPeriodicInput(PeriodicInput input) {
  const std::string who = "HybridAutomaton::AddPeriodicInput('" + input.name + "'): ";
  if (!(std::isfinite(input.period) && input.period > 0.0)) {
    throw std::invalid_argument(who + "period = " + std::to_string(input.period) +
                                " s is out of range: must be finite and > 0");
  }
  if (!(std::isfinite(input.offset) && input.offset >= 0.0)) {
    throw std::invalid_argument(who + "offset = " + std::to_string(input.offset) +
                                " s is out of range: must be finite and >= 0");
  }
  if (!input.update) throw std::invalid_argument(who + "empty update");
  periodic_.push_back(std::move(input));
}

ModeId HybridAutomaton::FindMode(std::string_view name) const {
  for (ModeId i = 0; i < modes_.size(); ++i) {
    if (modes_[i]->name() == name) return i;
  }
  throw UnknownModeError("HybridAutomaton: no mode named '" + std::string(name) + "'", "",
                         std::string(name));
}

void HybridAutomaton::Validate() const {
  if (modes_.empty()) throw EmptyAutomatonError("HybridAutomaton: the automaton has no mode");
  for (const Transition& tr : transitions_) {
    const std::string label = "transition '" + tr.name + "' (" + tr.source + " -> " + tr.target + ")";
    for (const std::string* end : {&tr.source, &tr.target}) {
      bool found = false;
      for (const auto& m : modes_) found = found || m->name() == *end;
      if (!found) {
        throw UnknownModeError("HybridAutomaton: " + label + " names unknown mode '" + *end + "'",
                               tr.name, *end);
      }
    }
    if (!tr.guard.function) {
      throw InvalidTransitionError("HybridAutomaton: " + label + " has no guard function");
    }
    if (!(tr.guard.max_rate > 0.0) || std::isnan(tr.guard.max_rate)) {
      throw InvalidTransitionError("HybridAutomaton: " + label + " has guard max_rate = " +
                                   std::to_string(tr.guard.max_rate) + ", must be > 0");
    }
    if (tr.guard.level && tr.guard.direction == TriggerDirection::kEither) {
      throw InvalidTransitionError("HybridAutomaton: " + label +
                                   " has a level guard with TriggerDirection::kEither: a level "
                                   "guard needs a post-crossing side (g <= 0 or g > 0)");
    }
    if (tr.guard.level && tr.kind == TransitionKind::kPermissive) {
      throw InvalidTransitionError("HybridAutomaton: " + label +
                                   " is permissive with a level guard: only urgent transitions "
                                   "fire on their guard");
    }
    const Mode& src = mode(FindMode(tr.source));
    const Mode& dst = mode(FindMode(tr.target));
    if (!tr.reset && src.state_size() != dst.state_size()) {
      throw StateSizeMismatchError("HybridAutomaton: " + label +
                                   " has the identity reset but mode '" + tr.source +
                                   "' has state size " + std::to_string(src.state_size()) +
                                   " and mode '" + tr.target + "' has " +
                                   std::to_string(dst.state_size()));
    }
  }
}

PeriodicInput& HybridAutomaton::periodic_input(std::string_view name) {
  for (PeriodicInput& p : periodic_) {
    if (p.name == name) return p;
  }
  throw std::out_of_range("HybridAutomaton: no periodic input '" + std::string(name) + "'");
}

}  // namespace heliguard::automaton
