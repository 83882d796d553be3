// Sine and cosine of an attitude angle for the 6-DOF step and the controllers that run with it.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace heliguard::dynamics {

struct SinCos {
  double sin = 0.0;
  double cos = 1.0;
};

namespace detail {

inline constexpr double kSinCosPerRadian = 64.0;  // nodes per radian: a power of two, so k / 64 is exact
inline constexpr int kSinCosHalfSpan = 512;       // nodes k = -512 .. 512 cover |angle| <= 8 + 1/128
inline constexpr double kSinCosRange = 8.0;

// sin and cos of k / 64 rad by their Taylor series in long double, summed to x^81 / 81! (below
// 1e-47 at |x| = 8): the largest term, 8^8 / 8! ~ 416, leaves the sum within 416 x 2^-64 ~ 2.3e-17
// of the truth before its rounding to double.
constexpr SinCos SinCosNode(int k) {
  const long double x = k / 64.0L;
  long double sin_term = x, cos_term = 1.0L, sin_sum = 0.0L, cos_sum = 0.0L;
  for (int n = 0; n < 41; ++n) {
    sin_sum += sin_term;
    cos_sum += cos_term;
    sin_term *= -x * x / static_cast<long double>((2 * n + 2) * (2 * n + 3));
    cos_term *= -x * x / static_cast<long double>((2 * n + 1) * (2 * n + 2));
  }
  return {static_cast<double>(sin_sum), static_cast<double>(cos_sum)};
}

constexpr std::array<SinCos, 2 * kSinCosHalfSpan + 1> SinCosNodes() {
  std::array<SinCos, 2 * kSinCosHalfSpan + 1> nodes{};
  for (int k = -kSinCosHalfSpan; k <= kSinCosHalfSpan; ++k) {
    nodes[static_cast<std::size_t>(k + kSinCosHalfSpan)] = SinCosNode(k);
  }
  return nodes;
}

inline constexpr std::array<SinCos, 2 * kSinCosHalfSpan + 1> kSinCosNodes = SinCosNodes();

}  // namespace detail

/// sin(angle) and cos(angle), angle in radians, from a compile-time table of both at multiples
/// of 1/64 rad and the Taylor series of the remainder d (|d| <= 1/128: the sine to d^7, the
/// cosine to d^6, each truncated below 1e-21):
///   sin(k/64 + d) = sin(k/64) cos d + cos(k/64) sin d,  cos(k/64 + d) = cos(k/64) cos d - sin(k/64) sin d.
/// A pure function of `angle` (no state, thread-safe, no allocation), about a third of libm's
/// instructions, and within 4.5e-16 of libm's values in absolute terms (dynamics_plant_test
/// sweeps it). Angles beyond +-8 rad, NaN and infinity go to std::sin and std::cos.
inline SinCos SinCosOf(double angle) {
  using detail::kSinCosPerRadian;
  if (!(std::abs(angle) <= detail::kSinCosRange)) [[unlikely]] return {std::sin(angle), std::cos(angle)};
  const double scaled = angle * kSinCosPerRadian;  // exact
  const int k = static_cast<int>(scaled + std::copysign(0.5, scaled));
  // angle and k / 64 are within a factor of two of each other (or k = 0), so d is exact.
  const double d = angle - k / kSinCosPerRadian;
  const double d2 = d * d;
  // |d| <= 2^-7: the first omitted terms are d^9 / 9! < 3e-25 and d^8 / 8! < 4e-22.
  const double sin_d = d + d * d2 * (-1.0 / 6.0 + d2 * (1.0 / 120.0 - d2 * (1.0 / 5040.0)));
  const double cos_d = 1.0 + d2 * (-0.5 + d2 * (1.0 / 24.0 - d2 * (1.0 / 720.0)));
  const SinCos& n = detail::kSinCosNodes[static_cast<std::size_t>(k + detail::kSinCosHalfSpan)];
  return {n.sin * cos_d + n.cos * sin_d, n.cos * cos_d - n.sin * sin_d};
}

}  // namespace heliguard::dynamics
