// GPS sensor.
#include <heliguard/dynamics/sensors.h>

#include <heliguard/common/validate.h>

namespace heliguard::dynamics {

GpsSensor::GpsSensor(double horizontal_sigma, std::uint64_t seed)
    : sigma_(horizontal_sigma), noise_(seed) {
  common::RequireNonNegative("GpsSensor", "horizontal_sigma", horizontal_sigma, "m");
}

Eigen::Vector3d GpsSensor::Measure(const Eigen::Vector3d& true_position_ned) {
  Eigen::Vector3d p = true_position_ned;
  p[0] += sigma_ * noise_.Next();
  p[1] += sigma_ * noise_.Next();
  return p;
}

}  // namespace heliguard::dynamics
