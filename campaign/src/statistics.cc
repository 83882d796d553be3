// Incomplete beta by its continued fraction (evaluated with the modified Lentz method), its
// inverse by bisection, and the interval and quantile built on them.
#include <heliguard/campaign/statistics.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace heliguard::campaign {
namespace {

// The continued fraction for I_x(a, b) / (x^a (1-x)^b / (a B(a, b))); converges fast for
// x < (a + 1) / (a + b + 2).
double BetaFraction(double x, double a, double b) {
  constexpr double kTiny = 1e-300, kEps = 1e-15;
  double c = 1.0, d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double f = d;
  for (int m = 1; m <= 10000; ++m) {
    for (int odd = 0; odd < 2; ++odd) {
      // Even terms m(b - m)x / ((a + 2m - 1)(a + 2m)); odd terms -(a + m)(a + b + m)x / ((a + 2m)(a + 2m + 1)).
      const double num = odd == 0 ? m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m))
                                  : -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
      d = 1.0 + num * d;
      if (std::abs(d) < kTiny) d = kTiny;
      c = 1.0 + num / c;
      if (std::abs(c) < kTiny) c = kTiny;
      d = 1.0 / d;
      const double delta = c * d;
      f *= delta;
      if (odd == 1 && std::abs(delta - 1.0) < kEps) return f;
    }
  }
  return f;  // not reached for the arguments used here (n up to 1e9)
}

// x with I_x(a, b) = p, by bisection (I is increasing in x).
double InverseBeta(double p, double a, double b) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200 && hi - lo > 1e-16; ++i) {
    const double mid = 0.5 * (lo + hi);
    (RegularizedIncompleteBeta(mid, a, b) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double RegularizedIncompleteBeta(double x, double a, double b) {
  if (!(a > 0.0 && b > 0.0 && x >= 0.0 && x <= 1.0)) {
    throw std::invalid_argument("RegularizedIncompleteBeta: need a > 0, b > 0 and x in [0, 1]");
  }
  if (x == 0.0 || x == 1.0) return x;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  if (x < (a + 1.0) / (a + b + 2.0)) return std::exp(log_front) * BetaFraction(x, a, b) / a;
  return 1.0 - std::exp(log_front) * BetaFraction(1.0 - x, b, a) / b;  // I_x(a, b) = 1 - I_{1-x}(b, a)
}

Interval ClopperPearson(long k, long n, double confidence) {
  if (n < 1 || k < 0 || k > n) {
    throw std::invalid_argument("ClopperPearson: k = " + std::to_string(k) + " of n = " + std::to_string(n) +
                                " is out of range: need n >= 1 and 0 <= k <= n");
  }
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("ClopperPearson: confidence must be in (0, 1)");
  const double alpha = 1.0 - confidence;
  const double kd = static_cast<double>(k), nd = static_cast<double>(n);
  Interval out;
  // Lower: the p with P(X >= k | p) = alpha/2, i.e. the alpha/2 quantile of Beta(k, n - k + 1).
  out.lower = k == 0 ? 0.0 : InverseBeta(alpha / 2.0, kd, nd - kd + 1.0);
  out.upper = k == n ? 1.0 : InverseBeta(1.0 - alpha / 2.0, kd + 1.0, nd - kd);
  return out;
}

Ratio RateRatio(long k1, long n1, long k2, long n2, double confidence) {
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("RateRatio: confidence must be in (0, 1)");
  const double each = 1.0 - (1.0 - confidence) / 2.0;
  const Interval a = ClopperPearson(k1, n1, each), b = ClopperPearson(k2, n2, each);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double r1 = static_cast<double>(k1) / static_cast<double>(n1);
  const double r2 = static_cast<double>(k2) / static_cast<double>(n2);
  Ratio out;
  out.ratio = k2 > 0 ? r1 / r2 : (k1 > 0 ? kInf : std::numeric_limits<double>::quiet_NaN());
  out.lower = a.lower / b.upper;  // b.upper > 0 always
  out.upper = b.lower > 0.0 ? a.upper / b.lower : kInf;
  return out;
}

double Quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("Quantile: no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("Quantile: q must be in [0, 1]");
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

}  // namespace heliguard::campaign
