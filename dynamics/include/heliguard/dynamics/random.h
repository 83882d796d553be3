// Reproducible Gaussian noise: the same seed gives the same numbers with the same maths library.
#pragma once

#include <cstdint>
#include <random>

namespace heliguard::dynamics {

/// Standard normal samples from std::mt19937_64 (whose sequence the C++ standard fixes) by the
/// Box-Muller transform written here, because std::normal_distribution's algorithm is left to
/// each standard library. The uniform stream is identical everywhere; the normals are identical
/// wherever std::log, std::sin and std::cos are (the same libm), and agree to ~1 ulp elsewhere.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed) : engine_(seed) {}

  /// One N(0, 1) sample.
  double Next();
  /// A uniform sample in [0, 1) with 53 random bits.
  double Uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace heliguard::dynamics
