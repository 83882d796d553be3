// Classic fixed-step fourth-order Runge-Kutta integrator over Eigen state vectors.
#pragma once

#include <heliguard/automaton/state_vector.h>

namespace heliguard::automaton {

/// Fixed-step RK4. The flow is any callable `f(t, x, xdot)` that writes dx/dt into `xdot`
/// (t in s). All scratch vectors are sized once in the constructor, so Step() never
/// allocates, for fixed-size and dynamic states alike.
template <StateVector State>
class Rk4 {
 public:
  /// `size` is the state dimension; it defaults to the compile-time size of a fixed-size
  /// State and must be given (> 0) for a dynamic one.
  explicit Rk4(Eigen::Index size = State::RowsAtCompileTime) : size_(size) {
    for (State* v : {&k1_, &k2_, &k3_, &k4_, &stage_}) {
      internal::SizeStateVector(*v, size, "Rk4");
    }
  }

  Eigen::Index size() const { return size_; }

  /// Advances `x` from time `t` by `h` seconds.
  template <class Flow>
  void Step(Flow&& f, double t, double h, State& x) {
    internal::CheckStateSize(x, size_, "Rk4::Step");
    f(t, x, k1_);
    Stages(f, t, h, x);
  }

  /// Same, with the first stage f(t, x) already known (e.g. from the previous step's end,
  /// as a simulator that also builds a Hermite dense output has it): three evaluations.
  template <class Flow>
  void Step(Flow&& f, double t, double h, State& x, const State& xdot_at_start) {
    internal::CheckStateSize(x, size_, "Rk4::Step");
    internal::CheckStateSize(xdot_at_start, size_, "Rk4::Step");
    k1_ = xdot_at_start;
    Stages(f, t, h, x);
  }

 private:
  template <class Flow>
  void Stages(Flow& f, double t, double h, State& x) {
    const double half = 0.5 * h;
    stage_ = x + half * k1_;
    f(t + half, stage_, k2_);
    stage_ = x + half * k2_;
    f(t + half, stage_, k3_);
    stage_ = x + h * k3_;
    f(t + h, stage_, k4_);
    x += (h / 6.0) * (k1_ + 2.0 * (k2_ + k3_) + k4_);
  }

  Eigen::Index size_;
  State k1_, k2_, k3_, k4_, stage_;
};

}  // namespace heliguard::automaton
