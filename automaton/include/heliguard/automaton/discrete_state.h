// The discrete part of a run's state: numeric variables the flows may read, and one value of
// any copyable type the engine carries without looking into it.
#pragma once

#include <heliguard/automaton/mode.h>

#include <any>
#include <stdexcept>
#include <string>
#include <typeinfo>
#include <utility>

namespace heliguard::automaton {

/// What a run holds besides its mode, time and continuous state (Drake's discrete and abstract
/// state):
///   values(): numeric discrete variables (held controller outputs, timers), which the flows
///             and invariants read and only discrete inputs and resets change;
///   data():   one value of any copyable type the engine never reads: a controller's
///             integrators and filters, intruder tracks, a random generator's state.
/// The simulator owns both, so a copy of the simulator copies the whole run, and a reset that
/// throws leaves both as they were. A function that only needs the numbers may take a
/// `const Vector&` (or `Vector&`) in its place: the state converts to its values.
class DiscreteState {
 public:
  DiscreteState() = default;
  DiscreteState(Vector values) : values_(std::move(values)) {}  // a state without data
  DiscreteState(Vector values, std::any data) : values_(std::move(values)), data_(std::move(data)) {}

  Vector& values() { return values_; }
  const Vector& values() const { return values_; }
  operator Vector&() { return values_; }
  operator const Vector&() const { return values_; }
  double& operator[](Eigen::Index i) { return values_[i]; }
  double operator[](Eigen::Index i) const { return values_[i]; }
  Eigen::Index size() const { return values_.size(); }

  std::any& data() { return data_; }
  const std::any& data() const { return data_; }
  /// The data as a T; std::logic_error naming both types if it holds something else (or nothing).
  template <class T>
  T& Get() {
    T* p = std::any_cast<T>(&data_);
    if (p == nullptr) ThrowWrongType(typeid(T));
    return *p;
  }
  template <class T>
  const T& Get() const {
    const T* p = std::any_cast<T>(&data_);
    if (p == nullptr) ThrowWrongType(typeid(T));
    return *p;
  }

 private:
  [[noreturn]] void ThrowWrongType(const std::type_info& wanted) const {
    throw std::logic_error(std::string("DiscreteState::Get: the run's data is ") +
                           (data_.has_value() ? data_.type().name() : "empty") + ", not " + wanted.name());
  }

  Vector values_;
  std::any data_;
};

}  // namespace heliguard::automaton
