// RK4 and Dormand-Prince 5(4): observed order, error control, dense output, no allocation.

// Eigen allocates dynamic vectors with malloc, which the counting operator new does not see:
// make every Eigen heap allocation in this file checkable, and count failed checks ourselves
// (eigen_assert is compiled out in Release otherwise).
#include <atomic>
inline std::atomic<int> g_eigen_check_failures{0};
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x)                                    \
  do {                                                     \
    if (!(x)) g_eigen_check_failures.fetch_add(1);         \
  } while (false)
#include <heliguard/automaton/dormand_prince.h>
#include <heliguard/automaton/rk4.h>

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "support/allocation_counter.h"

namespace heliguard::automaton {
namespace {

// Harmonic oscillator x'' = -x from (1, 0): the solution is (cos t, -sin t).
struct Oscillator {
  template <class V>
  void operator()(double, const V& x, V& xdot) const {
    xdot[0] = x[1];
    xdot[1] = -x[0];
  }
};

// y' = -2 t y, y(0) = 1: y = exp(-t^2). Catches wrong stage times.
struct Gaussian {
  template <class V>
  void operator()(double t, const V& x, V& xdot) const {
    xdot[0] = -2.0 * t * x[0];
    xdot[1] = x[1];  // y = e^t, a second, growing component
  }
};

template <class V>
V Make(double a, double b) {
  V v(2);
  v << a, b;
  return v;
}

template <class V>
class IntegratorTest : public ::testing::Test {};
using StateTypes = ::testing::Types<Eigen::Vector2d, Eigen::VectorXd>;
TYPED_TEST_SUITE(IntegratorTest, StateTypes);

// Global error at T = 2 after N fixed steps, for the Gaussian problem.
template <class V, class Method>
double FixedStepError(Method& method, int n) {
  V x = Make<V>(1.0, 1.0);
  const double t_end = 2.0, h = t_end / n;
  for (int i = 0; i < n; ++i) method.Step(Gaussian{}, i * h, h, x);
  return std::hypot(x[0] - std::exp(-t_end * t_end), x[1] - std::exp(t_end));
}

// The order p is observed as log2(e(h) / e(h/2)); it must approach the method's order as h
// shrinks (in the asymptotic range the next term is O(h), hence the +-0.3 window). The step
// counts are chosen inside that range and so that the finest error stays well above
// round-off (~1e-15).
TYPED_TEST(IntegratorTest, Rk4ObservedOrderIsFour) {
  Rk4<TypeParam> rk4(2);
  for (int n : {40, 80, 160}) {
    const double order = std::log2(FixedStepError<TypeParam>(rk4, n) /
                                   FixedStepError<TypeParam>(rk4, 2 * n));
    EXPECT_NEAR(order, 4.0, 0.3) << "n = " << n;
  }
}

TYPED_TEST(IntegratorTest, DormandPrinceFixedStepObservedOrderIsFive) {
  DormandPrince54<TypeParam> dp({}, 2);
  for (int n : {40, 80, 160}) {
    const double order = std::log2(FixedStepError<TypeParam>(dp, n) /
                                   FixedStepError<TypeParam>(dp, 2 * n));
    EXPECT_NEAR(order, 5.0, 0.3) << "n = " << n;
  }
}

// The exact flow of the oscillator over dt from x0: a rotation by dt.
template <class V>
V OscillatorFlow(const V& x0, double dt) {
  return Make<V>(std::cos(dt) * x0[0] + std::sin(dt) * x0[1],
                 -std::sin(dt) * x0[0] + std::cos(dt) * x0[1]);
}

// Error control bounds the local error: every accepted step, compared with the exact flow from
// that step's own start, is within atol + rtol |x| (the controller estimates the error of the
// embedded fourth-order solution and keeps the fifth-order one, which is more accurate still).
// The global error after 10 s is the sum of ~10 s / h such local errors partly cancelling;
// on this problem it stays within 10 tol, which we check too.
TYPED_TEST(IntegratorTest, DormandPrinceAdaptiveErrorIsUnderTolerance) {
  for (double tol : {1e-5, 1e-7, 1e-9}) {
    DormandPrinceOptions opt;
    opt.relative_tolerance = tol;
    opt.absolute_tolerance = tol;
    DormandPrince54<TypeParam> dp(opt, 2);
    TypeParam x = Make<TypeParam>(1.0, 0.0);
    TypeParam start = x;
    double h = 0.0, worst_local = 0.0;
    const double t_end = 10.0;
    const DormandPrinceStats stats =
        dp.Integrate(Oscillator{}, 0.0, t_end, x, h, [&](double t0, double t1, const TypeParam& x1) {
          const TypeParam exact = OscillatorFlow(start, t1 - t0);
          const double scale = tol + tol * std::max(start.cwiseAbs().maxCoeff(), x1.cwiseAbs().maxCoeff());
          worst_local = std::max(worst_local, (x1 - exact).cwiseAbs().maxCoeff() / scale);
          start = x1;
        });
    EXPECT_LE(worst_local, 1.0) << "tol = " << tol;
    const double global = std::hypot(x[0] - std::cos(t_end), x[1] + std::sin(t_end));
    EXPECT_LT(global, 10.0 * tol) << "tol = " << tol << ", steps = " << stats.accepted_steps;
    EXPECT_GT(stats.accepted_steps, 5);
  }
}

// The continuous extension is exact at both ends of a step and fourth-order inside it. Error
// control does not bound the interpolant, but its error is of the size of the step's local
// error, which the controller keeps near atol + rtol |x| (2e-8 here, |x| <= 1). Against the
// exact flow from each step's start we check that bound, which holds with a margin of ~2 on
// this problem: an empirical bound, tight enough to catch a wrong coefficient (that gives
// errors orders of magnitude larger).
TYPED_TEST(IntegratorTest, DenseOutputMatchesSolutionBetweenSteps) {
  DormandPrinceOptions opt;
  opt.relative_tolerance = 1e-8;
  opt.absolute_tolerance = 1e-8;
  DormandPrince54<TypeParam> dp(opt, 2);
  TypeParam x = Make<TypeParam>(1.0, 0.0);
  TypeParam at = Make<TypeParam>(0.0, 0.0);
  TypeParam start = x;
  double h = 0.0, worst = 0.0;
  int checked = 0;
  dp.Integrate(Oscillator{}, 0.0, 10.0, x, h, [&](double t0, double t1, const TypeParam& x1) {
    // Ends: exactly the step's start and end states.
    dp.Interpolate(t0, at);
    EXPECT_EQ(at, start);
    dp.Interpolate(t1, at);
    EXPECT_NEAR((at - x1).norm(), 0.0, 1e-15);
    for (int k = 1; k < 10; ++k) {
      const double t = t0 + (t1 - t0) * k / 10.0;
      dp.Interpolate(t, at);
      worst = std::max(worst, (at - OscillatorFlow(start, t - t0)).cwiseAbs().maxCoeff());
      ++checked;
    }
    start = x1;
  });
  EXPECT_GT(checked, 50);
  EXPECT_LT(worst, 2e-8);
}

// Fixed steps h and h/2 from the same start: the interpolation error at mid-step is local,
// O(h^5), so halving h divides it by about 2^5 = 32 (window 20..45 for the next-order term).
TYPED_TEST(IntegratorTest, DenseOutputIsLocallyFifthOrder) {
  auto mid_error = [](double h) {
    DormandPrince54<TypeParam> dp({}, 2);
    TypeParam x = Make<TypeParam>(1.0, 0.0), at = Make<TypeParam>(0.0, 0.0);
    dp.Step(Oscillator{}, 0.0, h, x);
    dp.Interpolate(0.5 * h, at);
    return std::hypot(at[0] - std::cos(0.5 * h), at[1] + std::sin(0.5 * h));
  };
  const double ratio = mid_error(0.4) / mid_error(0.2);
  EXPECT_GT(ratio, 20.0);
  EXPECT_LT(ratio, 45.0);
}

TYPED_TEST(IntegratorTest, StepsDoNotAllocate) {
  Rk4<TypeParam> rk4(2);
  DormandPrince54<TypeParam> dp({}, 2);
  TypeParam x = Make<TypeParam>(1.0, 0.0), y = x, at = x;
  const std::size_t before = heliguard::testing::AllocationCount();
  const int failures_before = g_eigen_check_failures.load();
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 0; i < 100; ++i) {
    rk4.Step(Oscillator{}, 0.01 * i, 0.01, x);
    dp.TryStep(Oscillator{}, 0.01 * i, 0.01, y);
    dp.Interpolate(0.01 * i + 0.005, at);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(heliguard::testing::AllocationCount(), before);
  EXPECT_EQ(g_eigen_check_failures.load(), failures_before);
}

// The checks above must be able to fail: an Eigen heap allocation while forbidden is counted.
TEST(DormandPrinceTest, ForbiddenEigenAllocationIsDetected) {
  const int before = g_eigen_check_failures.load();
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::VectorXd v(16);
  Eigen::internal::set_is_malloc_allowed(true);
  v.setZero();
  EXPECT_GT(g_eigen_check_failures.load(), before);
  g_eigen_check_failures = before;
}

TEST(DormandPrinceTest, RejectedStepLeavesStateAndDenseOutputAlone) {
  DormandPrinceOptions opt;
  opt.relative_tolerance = 1e-10;
  opt.absolute_tolerance = 1e-10;
  DormandPrince54<Eigen::Vector2d> dp(opt);
  Eigen::Vector2d x(1.0, 0.0);
  const Eigen::Vector2d before = x;
  const DormandPrinceStepResult r = dp.TryStep(Oscillator{}, 0.0, 1.0, x);
  EXPECT_FALSE(r.accepted);
  EXPECT_GT(r.error_norm, 1.0);
  EXPECT_LT(r.next_step, 1.0);
  EXPECT_EQ(x, before);  // a rejected step leaves the state alone
  EXPECT_FALSE(dp.has_dense_output());

  // Accept a small step, then have a large one rejected: the accepted step's dense output
  // must survive the rejected attempt unchanged.
  ASSERT_TRUE(dp.TryStep(Oscillator{}, 0.0, 0.01, x).accepted);
  Eigen::Vector2d mid_before, mid_after;
  dp.Interpolate(0.005, mid_before);
  ASSERT_FALSE(dp.TryStep(Oscillator{}, 0.01, 1.0, x).accepted);
  dp.Interpolate(0.005, mid_after);
  EXPECT_EQ(mid_before, mid_after);
  EXPECT_NEAR(mid_after[0], std::cos(0.005), 1e-12);
}

TEST(DormandPrinceTest, NonPositiveOrNonFiniteStepsAreRejected) {
  DormandPrince54<Eigen::Vector2d> dp;
  Eigen::Vector2d x(1.0, 0.0);
  EXPECT_THROW(dp.TryStep(Oscillator{}, 0.0, 0.0, x), std::invalid_argument);
  EXPECT_THROW(dp.Step(Oscillator{}, 0.0, -0.1, x), std::invalid_argument);
  EXPECT_THROW(dp.TryStep(Oscillator{}, 0.0, NAN, x), std::invalid_argument);
  double h = 0.1;
  EXPECT_THROW(dp.Integrate(Oscillator{}, 0.0, INFINITY, x, h), std::invalid_argument);
}

TEST(DormandPrinceTest, IntegrateRespectsMaxStep) {
  DormandPrinceOptions opt;
  opt.max_step = 0.01;
  DormandPrince54<Eigen::Vector2d> dp(opt);
  Eigen::Vector2d x(1.0, 0.0);
  double h = 0.5, longest = 0.0;
  dp.Integrate(Oscillator{}, 0.0, 1.0, x, h,
               [&](double t0, double t1, const Eigen::Vector2d&) { longest = std::max(longest, t1 - t0); });
  EXPECT_LE(longest, 0.01 * (1.0 + 1e-12));
}

TEST(DormandPrinceTest, InterpolateOutsideTheStepThrows) {
  DormandPrince54<Eigen::Vector2d> dp;
  Eigen::Vector2d x(1.0, 0.0), at;
  EXPECT_THROW(dp.Interpolate(0.0, at), std::out_of_range);
  dp.Step(Oscillator{}, 0.0, 0.1, x);
  EXPECT_NO_THROW(dp.Interpolate(0.05, at));
  EXPECT_THROW(dp.Interpolate(0.2, at), std::out_of_range);
}

TEST(DormandPrinceTest, BadOptionsNameTheField) {
  DormandPrinceOptions opt;
  opt.relative_tolerance = -1.0;
  try {
    DormandPrince54<Eigen::Vector2d> dp(opt);
    FAIL() << "negative tolerance accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("relative_tolerance = -1"), std::string::npos) << e.what();
  }
}

TEST(IntegratorSizeTest, MismatchedSizesAreRejected) {
  EXPECT_THROW(Rk4<Eigen::VectorXd>(0), std::invalid_argument);
  EXPECT_THROW(Rk4<Eigen::Vector2d>(3), std::invalid_argument);
  Rk4<Eigen::VectorXd> rk4(2);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(3);
  EXPECT_THROW(rk4.Step(Oscillator{}, 0.0, 0.1, x), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::automaton
