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
