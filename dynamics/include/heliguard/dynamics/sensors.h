// GPS position sensor with seeded Gaussian horizontal noise.
#pragma once

#include <heliguard/dynamics/random.h>

#include <Eigen/Core>

#include <cstdint>

namespace heliguard::dynamics {

/// Horizontal GPS error model: each measurement adds independent N(0, sigma^2) noise to the
/// north and east coordinates; the down coordinate (from a barometer, in practice) is returned
/// unchanged. The paper's default is sigma = 5 m. Same seed, same sequence.
class GpsSensor {
 public:
  /// Throws std::invalid_argument if `horizontal_sigma` (m) is negative or not finite.
  explicit GpsSensor(double horizontal_sigma = 5.0, std::uint64_t seed = 1);

  /// A noisy copy of `true_position_ned` (m).
  Eigen::Vector3d Measure(const Eigen::Vector3d& true_position_ned);

  double horizontal_sigma() const { return sigma_; }

 private:
  double sigma_;
  GaussianNoise noise_;
};

}  // namespace heliguard::dynamics
