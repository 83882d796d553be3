// Exact binomial intervals and quantiles, against closed forms and a direct binomial sum.
#include <heliguard/campaign/statistics.h>

#include <gtest/gtest.h>

#include <cmath>

namespace heliguard::campaign {
namespace {

TEST(StatisticsTest, IncompleteBetaClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.9, 1.0}) {
    EXPECT_NEAR(RegularizedIncompleteBeta(x, 1.0, 1.0), x, 1e-14);
    EXPECT_NEAR(RegularizedIncompleteBeta(x, 3.5, 1.0), std::pow(x, 3.5), 1e-13);
    EXPECT_NEAR(RegularizedIncompleteBeta(x, 1.0, 2.0), 1.0 - (1.0 - x) * (1.0 - x), 1e-13);
  }
  EXPECT_NEAR(RegularizedIncompleteBeta(0.5, 40.0, 40.0), 0.5, 1e-12);  // symmetry
  EXPECT_THROW(RegularizedIncompleteBeta(1.5, 1.0, 1.0), std::invalid_argument);
  EXPECT_THROW(RegularizedIncompleteBeta(0.5, 0.0, 1.0), std::invalid_argument);
}

// With no violation in n trials the upper bound solves (1 - p)^n = alpha / 2; with all
// violations the lower bound solves p^n = alpha / 2.
TEST(StatisticsTest, ClopperPearsonAtTheEnds) {
  for (long n : {1L, 10L, 1000L, 100000L}) {
    const Interval none = ClopperPearson(0, n);
    EXPECT_EQ(none.lower, 0.0);
    EXPECT_NEAR(none.upper, 1.0 - std::pow(0.025, 1.0 / n), 1e-12);
    const Interval all = ClopperPearson(n, n);
    EXPECT_EQ(all.upper, 1.0);
    EXPECT_NEAR(all.lower, std::pow(0.025, 1.0 / n), 1e-12);
  }
}

// Inside, the bounds are where the binomial tails are alpha / 2: checked by summing the
// binomial probabilities directly (no beta function involved).
double BinomialTail(long k_from, long k_to, long n, double p) {
  double sum = 0.0;
  for (long k = k_from; k <= k_to; ++k) {
    sum += std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
                    (n - k) * std::log1p(-p));
  }
  return sum;
}

TEST(StatisticsTest, ClopperPearsonTailsAreAlphaOverTwo) {
  struct Case {
    long k, n;
  };
  for (const Case c : {Case{5, 100}, Case{1, 1000}, Case{37, 250}, Case{999, 1000}}) {
    const Interval ci = ClopperPearson(c.k, c.n);
    EXPECT_NEAR(BinomialTail(c.k, c.n, c.n, ci.lower), 0.025, 1e-9) << c.k << "/" << c.n;
    EXPECT_NEAR(BinomialTail(0, c.k, c.n, ci.upper), 0.025, 1e-9) << c.k << "/" << c.n;
    EXPECT_LT(ci.lower, static_cast<double>(c.k) / c.n);
    EXPECT_GT(ci.upper, static_cast<double>(c.k) / c.n);
  }
  // The textbook figure for 5 of 100: [0.0164, 0.1128].
  const Interval five = ClopperPearson(5, 100);
  EXPECT_NEAR(five.lower, 0.0164, 5e-5);
  EXPECT_NEAR(five.upper, 0.1128, 5e-5);
  EXPECT_THROW(ClopperPearson(3, 2), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(0, 0), std::invalid_argument);
  EXPECT_THROW(ClopperPearson(1, 2, 1.0), std::invalid_argument);
}

// The ratio's interval is the two 97.5 % intervals' far ends; its coverage, summed exactly over
// every outcome of two independent binomials, is at least 95 % (Bonferroni's bound), and more.
TEST(StatisticsTest, RateRatioCoversTheTrueRatio) {
  const Ratio r = RateRatio(5, 100, 20, 200);
  const Interval a = ClopperPearson(5, 100, 0.975), b = ClopperPearson(20, 200, 0.975);
  EXPECT_DOUBLE_EQ(r.ratio, 0.5);
  EXPECT_DOUBLE_EQ(r.lower, a.lower / b.upper);
  EXPECT_DOUBLE_EQ(r.upper, a.upper / b.lower);
  struct Case {
    long n1, n2;
    double p1, p2;
  };
  for (const Case c : {Case{40, 40, 0.1, 0.3}, Case{60, 30, 0.02, 0.5}, Case{50, 50, 0.4, 0.4}}) {
    const auto pmf = [](long k, long n, double p) {
      return std::exp(std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0) + k * std::log(p) +
                      (n - k) * std::log1p(-p));
    };
    double covered = 0.0;
    for (long k1 = 0; k1 <= c.n1; ++k1) {
      for (long k2 = 0; k2 <= c.n2; ++k2) {
        const Ratio q = RateRatio(k1, c.n1, k2, c.n2);
        if (q.lower <= c.p1 / c.p2 && c.p1 / c.p2 <= q.upper) covered += pmf(k1, c.n1, c.p1) * pmf(k2, c.n2, c.p2);
      }
    }
    EXPECT_GE(covered, 0.95) << c.p1 << " / " << c.p2;
  }
}

TEST(StatisticsTest, RateRatioWithoutEvents) {
  const Ratio none = RateRatio(0, 1000, 40, 1000);  // no event mitigated: from 0
  EXPECT_EQ(none.ratio, 0.0);
  EXPECT_EQ(none.lower, 0.0);
  EXPECT_DOUBLE_EQ(none.upper, ClopperPearson(0, 1000, 0.975).upper / ClopperPearson(40, 1000, 0.975).lower);
  const Ratio unbounded = RateRatio(3, 1000, 0, 1000);  // none unmitigated: no upper bound
  EXPECT_TRUE(std::isinf(unbounded.ratio));
  EXPECT_TRUE(std::isinf(unbounded.upper));
  EXPECT_GT(unbounded.lower, 0.0);
  EXPECT_TRUE(std::isnan(RateRatio(0, 10, 0, 10).ratio));
  EXPECT_THROW(RateRatio(1, 0, 1, 10), std::invalid_argument);
  EXPECT_THROW(RateRatio(1, 10, 1, 10, 1.5), std::invalid_argument);
}

TEST(StatisticsTest, Quantiles) {
  const std::vector<double> v = {5.0, 1.0, 4.0, 2.0, 3.0};
  EXPECT_EQ(Quantile(v, 0.0), 1.0);
  EXPECT_EQ(Quantile(v, 1.0), 5.0);
  EXPECT_EQ(Quantile(v, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.1), 1.4);  // between the first two order statistics
  EXPECT_THROW(Quantile({}, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace heliguard::campaign
