// Statistics for campaign summaries: exact binomial intervals and quantiles.
#pragma once

#include <vector>

namespace heliguard::campaign {

/// The regularized incomplete beta function I_x(a, b), a, b > 0, x in [0, 1] (continued
/// fraction; relative accuracy ~1e-13 for a, b below 1e3, ~1e-10 near 1e5, 1e-7 near 1e9, from
/// the lgamma differences). Throws std::invalid_argument out of the domain.
double RegularizedIncompleteBeta(double x, double a, double b);

/// The Clopper-Pearson ("exact") interval for a binomial proportion: `k` successes in `n`
/// trials, two-sided confidence `confidence` (0.95 by default). Lower bound 0 for k = 0,
/// upper bound 1 for k = n. Throws std::invalid_argument for n < 1, k outside [0, n] or a
/// confidence outside (0, 1).
struct Interval {
  double lower = 0.0, upper = 1.0;
};
Interval ClopperPearson(long k, long n, double confidence = 0.95);

/// The ratio of two binomial rates, k1 of n1 over k2 of n2, with a conservative two-sided
/// interval at `confidence`: each rate's Clopper-Pearson interval at 1 - (1 - confidence) / 2,
/// and the ratio of their far ends (lower1 / upper2, upper1 / lower2). Both intervals hold
/// together with probability at least `confidence` (Bonferroni) whatever the dependence between
/// the two samples, so it serves the same encounters flown two ways. `ratio` is NaN for
/// k1 = k2 = 0, infinite for k2 = 0 < k1; `upper` is infinite for k2 = 0. Throws
/// std::invalid_argument as ClopperPearson does.
struct Ratio {
  double ratio = 0.0, lower = 0.0, upper = 0.0;
};
Ratio RateRatio(long k1, long n1, long k2, long n2, double confidence = 0.95);

/// The q-quantile (q in [0, 1]) of `values` by linear interpolation between order statistics
/// (type 7, the common default); sorts a copy. Throws std::invalid_argument if empty.
double Quantile(std::vector<double> values, double q);

}  // namespace heliguard::campaign
