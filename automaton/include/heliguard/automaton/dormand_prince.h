// Adaptive Dormand-Prince 5(4) integrator with FSAL and a fourth-order dense output.
#pragma once

#include <heliguard/automaton/state_vector.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace heliguard::automaton {

/// Error control of DormandPrince54. The error of a step is measured per component against
/// `absolute_tolerance + relative_tolerance * max(|x_i(t)|, |x_i(t+h)|)` and combined as an
/// RMS norm; a step is accepted when that norm is at most 1.
struct DormandPrinceOptions {
  double relative_tolerance = 1e-8;   ///< dimensionless, > 0
  double absolute_tolerance = 1e-10;  ///< state units, > 0
  double min_step = 1e-12;            ///< s, > 0: a smaller step throws (stiffness or a singularity)
  double max_step = std::numeric_limits<double>::infinity();  ///< s, >= min_step
  double safety = 0.9;       ///< step-size safety factor, in (0, 1)
  double min_factor = 0.2;   ///< smallest step shrink per step, in (0, 1)
  double max_factor = 10.0;  ///< largest step growth per step, > 1

  /// Throws std::invalid_argument naming the first field out of range.
  void Validate() const;
};

/// Outcome of one attempted step.
struct DormandPrinceStepResult {
  bool accepted = false;
  double error_norm = 0.0;  ///< RMS of the scaled error estimate; <= 1 when accepted
  double next_step = 0.0;   ///< s, the step the controller proposes next
};

/// Counters of an Integrate() call.
struct DormandPrinceStats {
  long accepted_steps = 0;
  long rejected_steps = 0;
  long flow_evaluations = 0;
};

/// Dormand-Prince 5(4) (Dormand and Prince 1980; the dense output of Hairer, Norsett and
/// Wanner, "Solving ODEs I", II.6) over Eigen state vectors. The flow is any callable
/// `f(t, x, xdot)` writing dx/dt into `xdot`. Scratch is sized in the constructor: TryStep(),
/// Step() and Interpolate() never allocate.
///
/// After each accepted step the continuous extension of that step is available through
/// Interpolate() on [dense_begin(), dense_end()], at fourth order: the event locator of the
/// hybrid simulator root-finds on it instead of re-integrating.
template <StateVector State>
class DormandPrince54 {
 public:
  explicit DormandPrince54(DormandPrinceOptions options = {},
                           Eigen::Index size = State::RowsAtCompileTime)
      : options_(options), size_(size) {
    options_.Validate();
    for (State* v : {&k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &stage_, &x0_, &k1_at_, &err_,
                     &r1_, &r2_, &r3_, &r4_, &r5_}) {
      internal::SizeStateVector(*v, size, "DormandPrince54");
    }
  }

  const DormandPrinceOptions& options() const { return options_; }
  Eigen::Index size() const { return size_; }

  /// Attempts a step of `h` s from (t, x). When the error is within tolerance `x` becomes the
  /// state at t + h and the dense output covers [t, t + h]; otherwise `x` is left unchanged.
  /// `h` must be finite and > 0 (std::invalid_argument otherwise); it may exceed max_step,
  /// which bounds only the steps the controller proposes and Integrate() takes.
  template <class Flow>
  DormandPrinceStepResult TryStep(Flow&& f, double t, double h, State& x) {
    internal::CheckStateSize(x, size_, "DormandPrince54::TryStep");
    CheckStep(h, "TryStep");
    const double err = Attempt(f, t, h, x);
    DormandPrinceStepResult result;
    result.error_norm = err;
    if (err <= 1.0) {
      Accept(t, h, x);
      const double grow = err == 0.0 ? options_.max_factor
                                     : options_.safety * std::pow(err, -0.2);
      // After a rejection, do not grow at once (Hairer's rule): it avoids a reject loop.
      const double cap = last_rejected_ ? 1.0 : options_.max_factor;
      result.accepted = true;
      result.next_step = h * std::clamp(grow, options_.min_factor, cap);
      last_rejected_ = false;
    } else {
      const double shrink = std::max(options_.min_factor, options_.safety * std::pow(err, -0.2));
      result.next_step = h * shrink;
      last_rejected_ = true;
    }
    result.next_step = std::min(result.next_step, options_.max_step);
    return result;
  }

  /// One step of exactly `h` s with no error control (fixed-step use, order studies).
  /// Returns the error norm the adaptive controller would have seen.
  template <class Flow>
  double Step(Flow&& f, double t, double h, State& x) {
    internal::CheckStateSize(x, size_, "DormandPrince54::Step");
    CheckStep(h, "Step");
    const double err = Attempt(f, t, h, x);
    Accept(t, h, x);
    return err;
  }

  /// Integrates from (t, x) to `t_end` with adaptive steps, starting from a proposed step `h`
  /// (<= 0 picks one). On return `x` is the state at `t_end` and `h` the next proposed step.
  /// `on_step(t_begin, t_end, x)` is called after every accepted step, with the dense output
  /// valid on that interval. Throws std::runtime_error when the step falls below min_step.
  template <class Flow, class Observer>
  DormandPrinceStats Integrate(Flow&& f, double t, double t_end, State& x, double& h,
                               Observer&& on_step) {
    internal::CheckStateSize(x, size_, "DormandPrince54::Integrate");
    if (!std::isfinite(t) || !std::isfinite(t_end)) {
      throw std::invalid_argument("DormandPrince54::Integrate: t = " + std::to_string(t) +
                                  " s and t_end = " + std::to_string(t_end) +
                                  " s must be finite");
    }
    DormandPrinceStats stats;
    const long evals_before = evaluations_;
    if (!(h > 0.0) || !std::isfinite(h)) h = InitialStep(f, t, x, t_end - t);
    h = std::min(h, options_.max_step);
    while (t < t_end) {
      const bool last = t + h >= t_end;
      const double step = last ? t_end - t : h;
      // Below a few ulps of t, t + step would round back to t and the loop would never end.
      const double floor =
          std::max(options_.min_step, 16.0 * std::numeric_limits<double>::epsilon() * std::abs(t));
      if (step < floor && !last) {
        throw std::runtime_error("DormandPrince54: step size " + std::to_string(step) +
                                 " s fell below min_step at t = " + std::to_string(t) + " s");
      }
      const DormandPrinceStepResult r = TryStep(f, t, step, x);
      if (r.accepted) {
        ++stats.accepted_steps;
        const double t_begin = t;
        t = last ? t_end : t + step;
        on_step(t_begin, t, static_cast<const State&>(x));
        // A short final step says nothing about the step the solution wants next.
        if (!last || r.next_step > h) h = r.next_step;
      } else {
        ++stats.rejected_steps;
        h = r.next_step;
      }
    }
    stats.flow_evaluations = evaluations_ - evals_before;
    return stats;
  }

  /// Same as above without an observer.
  template <class Flow>
  DormandPrinceStats Integrate(Flow&& f, double t, double t_end, State& x, double& h) {
    return Integrate(f, t, t_end, x, h, [](double, double, const State&) {});
  }

  /// Hairer's starting-step heuristic (II.4) for a run of `span` s from (t, x). Allocation-free.
  template <class Flow>
  double InitialStep(Flow&& f, double t, const State& x, double span) {
    const double rtol = options_.relative_tolerance;
    const double atol = options_.absolute_tolerance;
    f(t, x, k1_);
    ++evaluations_;
    const auto scale = (atol + rtol * x.array().abs());
    const double n = static_cast<double>(size_);
    const double d0 = std::sqrt((x.array() / scale).square().sum() / n);
    const double d1 = std::sqrt((k1_.array() / scale).square().sum() / n);
    double h0 = (d0 < 1e-5 || d1 < 1e-5) ? 1e-6 : 0.01 * d0 / d1;
    h0 = std::min(h0, std::abs(span));
    stage_ = x + h0 * k1_;
    f(t + h0, stage_, k2_);
    ++evaluations_;
    const double d2 = std::sqrt(((k2_ - k1_).array() / scale).square().sum() / n) / h0;
    const double dmax = std::max(d1, d2);
    const double h1 = dmax <= 1e-15 ? std::max(1e-6, h0 * 1e-3) : std::pow(0.01 / dmax, 0.2);
    double h = std::min({100.0 * h0, h1, options_.max_step, std::abs(span)});
    k1_at_t_ = t;
    k1_at_ = x;
    k1_valid_ = true;
    return std::max(h, options_.min_step);
  }

  /// The state at time `t` in [dense_begin(), dense_end()] from the last accepted step.
  /// Throws std::out_of_range outside that interval or before any step.
  void Interpolate(double t, State& out) const {
    internal::CheckStateSize(out, size_, "DormandPrince54::Interpolate");
    if (!has_dense_) {
      throw std::out_of_range("DormandPrince54::Interpolate: no accepted step yet");
    }
    const double slack = 1e-12 * std::max(1.0, std::abs(dense_t1_));
    if (t < dense_t0_ - slack || t > dense_t1_ + slack) {
      throw std::out_of_range("DormandPrince54::Interpolate: t = " + std::to_string(t) +
                              " s is outside the last step [" + std::to_string(dense_t0_) + ", " +
                              std::to_string(dense_t1_) + "] s");
    }
    const double s = (t - dense_t0_) / (dense_t1_ - dense_t0_);
    const double s1 = 1.0 - s;
    out = r1_ + s * (r2_ + s1 * (r3_ + s * (r4_ + s1 * r5_)));
  }

  double dense_begin() const { return dense_t0_; }
  double dense_end() const { return dense_t1_; }
  bool has_dense_output() const { return has_dense_; }
  long flow_evaluations() const { return evaluations_; }

  /// Forgets the cached first stage and the dense output. Call it whenever the flow itself
  /// changes (a mode switch, a new held input): the cache of f(t, x) is keyed on (t, x) only,
  /// so a changed state or time is detected on its own, but a changed flow is not.
  void Reset() {
    k1_valid_ = false;
    has_dense_ = false;
    last_rejected_ = false;
  }

 private:
  // Butcher tableau of Dormand and Prince (1980), stage 7 = first-same-as-last.
  static constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
  static constexpr double a21 = 1.0 / 5;
  static constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
  static constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
  static constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561,
                          a54 = -212.0 / 729;
  static constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247,
                          a64 = 49.0 / 176, a65 = -5103.0 / 18656;
  static constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192,
                          b5 = -2187.0 / 6784, b6 = 11.0 / 84;
  // Fifth- minus fourth-order weights.
  static constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920,
                          e5 = -17253.0 / 339200, e6 = 22.0 / 525, e7 = -1.0 / 40;
  // Continuous extension (Hairer's dopri5 dense output).
  static constexpr double d1 = -12715105075.0 / 11282082432, d3 = 87487479700.0 / 32700410799,
                          d4 = -10690763975.0 / 1880347072, d5 = 701980252875.0 / 199316789632,
                          d6 = -1453857185.0 / 822651844, d7 = 69997945.0 / 29380423;

  void CheckStep(double h, const char* who) const {
    if (!(std::isfinite(h) && h > 0.0)) {
      throw std::invalid_argument(std::string("DormandPrince54::") + who + ": step h = " +
                                  std::to_string(h) + " s is out of range: must be finite and > 0");
    }
  }

  // Evaluates the stages from (t, x); leaves the fifth-order solution in stage_ and returns
  // the scaled error norm. x is not modified.
  template <class Flow>
  double Attempt(Flow& f, double t, double h, const State& x) {
    const bool reuse = k1_valid_ && t == k1_at_t_ && (x.array() == k1_at_.array()).all();
    if (!reuse) {
      f(t, x, k1_);
      ++evaluations_;
    }
    x0_ = x;
    stage_ = x + h * (a21 * k1_);
    f(t + c2 * h, stage_, k2_);
    stage_ = x + h * (a31 * k1_ + a32 * k2_);
    f(t + c3 * h, stage_, k3_);
    stage_ = x + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
    f(t + c4 * h, stage_, k4_);
    stage_ = x + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
    f(t + c5 * h, stage_, k5_);
    stage_ = x + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
    f(t + h, stage_, k6_);
    stage_ = x + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
    f(t + h, stage_, k7_);
    evaluations_ += 6;
    // k1 at (t, x) stays valid for a retry after a rejection.
    k1_valid_ = true;
    k1_at_t_ = t;
    k1_at_ = x;

    const double rtol = options_.relative_tolerance;
    const double atol = options_.absolute_tolerance;
    err_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
    const double sum = (err_.array() /
                        (atol + rtol * x.array().abs().max(stage_.array().abs())))
                           .square()
                           .sum();
    return std::sqrt(sum / static_cast<double>(size_));
  }

  // Commits the step computed by Attempt(): x <- fifth-order solution, dense output built,
  // and the last stage becomes the first stage of the next step.
  void Accept(double t, double h, State& x) {
    r1_ = x0_;
    r2_ = stage_ - x0_;
    r3_ = h * k1_ - r2_;
    r4_ = r2_ - h * k7_ - r3_;
    r5_ = h * (d1 * k1_ + d3 * k3_ + d4 * k4_ + d5 * k5_ + d6 * k6_ + d7 * k7_);
    x = stage_;
    dense_t0_ = t;
    dense_t1_ = t + h;
    has_dense_ = true;
    k1_ = k7_;
    k1_at_ = x;
    k1_at_t_ = t + h;
    k1_valid_ = true;
  }

  DormandPrinceOptions options_;
  Eigen::Index size_;
  State k1_, k2_, k3_, k4_, k5_, k6_, k7_, stage_, x0_, k1_at_, err_;
  State r1_, r2_, r3_, r4_, r5_;  // dense-output coefficients of the last accepted step
  double k1_at_t_ = 0.0;
  bool k1_valid_ = false;
  bool last_rejected_ = false;
  bool has_dense_ = false;
  double dense_t0_ = 0.0, dense_t1_ = 0.0;
  long evaluations_ = 0;
};

}  // namespace heliguard::automaton
