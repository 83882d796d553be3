// Shared requirements on the state types the integrators accept: Eigen column vectors.
#pragma once

#include <Eigen/Core>

#include <stdexcept>
#include <string>
#include <type_traits>

namespace heliguard::automaton {

/// A state type the integrators accept: an Eigen column vector of doubles, fixed-size
/// (e.g. Eigen::Matrix<double, 12, 1>) or dynamic (Eigen::VectorXd).
template <class State>
concept StateVector = requires {
  requires std::is_base_of_v<Eigen::MatrixBase<State>, State>;
  requires State::ColsAtCompileTime == 1;
  requires std::is_same_v<typename State::Scalar, double>;
};

namespace internal {

/// Allocates `v` to `size` rows; for a fixed-size type checks that `size` matches it.
/// Throws std::invalid_argument naming `who` when the size is unusable.
template <StateVector State>
void SizeStateVector(State& v, Eigen::Index size, const char* who) {
  if constexpr (State::RowsAtCompileTime == Eigen::Dynamic) {
    if (size <= 0) {
      throw std::invalid_argument(std::string(who) + ": state size = " + std::to_string(size) +
                                  " is out of range: a dynamic state needs size > 0");
    }
    v.resize(size);
  } else {
    if (size != State::RowsAtCompileTime) {
      throw std::invalid_argument(std::string(who) + ": state size = " + std::to_string(size) +
                                  " does not match the fixed size " +
                                  std::to_string(State::RowsAtCompileTime));
    }
  }
  v.setZero();
}

template <StateVector State>
void CheckStateSize(const State& x, Eigen::Index expected, const char* who) {
  if (x.size() != expected) {
    throw std::invalid_argument(std::string(who) + ": state has size " + std::to_string(x.size()) +
                                ", the integrator was built for " + std::to_string(expected));
  }
}

}  // namespace internal
}  // namespace heliguard::automaton
