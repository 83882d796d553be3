// Modes of a hybrid automaton: a named continuous flow with an optional invariant.
#pragma once

#include <Eigen/Core>

#include <functional>
#include <string>
#include <string_view>

namespace heliguard::automaton {

/// Continuous state of a mode. Its size is the mode's state_size().
using Vector = Eigen::VectorXd;

/// A mode describes a flow; it holds nothing that changes during a run (the Simulator owns the
/// hybrid state). `discrete` holds the run's discrete variables (held controller outputs,
/// traffic estimates...), which only discrete updates and resets change.
class Mode {
 public:
  virtual ~Mode() = default;

  /// Unique, non-empty name; transitions refer to the mode by it.
  virtual std::string_view name() const = 0;
  /// Dimension of the continuous state in this mode, > 0.
  virtual Eigen::Index state_size() const = 0;
  /// Writes xdot = f(t, x, discrete). Called many times per step: do not allocate.
  virtual void Flow(double t, const Vector& x, const Vector& discrete, Vector& xdot) const = 0;

  /// Whether the mode has an invariant. Without one the mode may be occupied anywhere.
  virtual bool has_invariant() const { return false; }
  /// Invariant value: >= 0 inside the mode's domain, < 0 outside. Only called if has_invariant().
  virtual double Invariant(double /*t*/, const Vector& /*x*/, const Vector& /*discrete*/) const {
    return 0.0;
  }
};

/// A mode made of lambdas, for quick cases.
class LambdaMode final : public Mode {
 public:
  using FlowFunction = std::function<void(double t, const Vector& x, const Vector& discrete,
                                          Vector& xdot)>;
  using InvariantFunction =
      std::function<double(double t, const Vector& x, const Vector& discrete)>;

  LambdaMode(std::string name, Eigen::Index state_size, FlowFunction flow,
             InvariantFunction invariant = {})
      : name_(std::move(name)),
        size_(state_size),
        flow_(std::move(flow)),
        invariant_(std::move(invariant)) {}

  std::string_view name() const override { return name_; }
  Eigen::Index state_size() const override { return size_; }
  void Flow(double t, const Vector& x, const Vector& d, Vector& xdot) const override {
    flow_(t, x, d, xdot);
  }
  bool has_invariant() const override { return static_cast<bool>(invariant_); }
  double Invariant(double t, const Vector& x, const Vector& d) const override {
    return invariant_(t, x, d);
  }
  bool has_flow() const { return static_cast<bool>(flow_); }

 private:
  std::string name_;
  Eigen::Index size_;
  FlowFunction flow_;
  InvariantFunction invariant_;
};

}  // namespace heliguard::automaton
