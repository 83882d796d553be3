// Constant and discrete-gust wind.
#include <heliguard/dynamics/wind.h>

#include <cmath>
#include <numbers>

#include <heliguard/common/validate.h>

namespace heliguard::dynamics {
namespace {

void RequireFiniteVector(const char* who, const char* field, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) common::RequireFinite(who, field, v[i], "m/s");
}

}  // namespace

ConstantWind::ConstantWind(const Eigen::Vector3d& velocity_ned) : velocity_(velocity_ned) {
  RequireFiniteVector("ConstantWind", "velocity_ned", velocity_);
}

DiscreteGustWind::DiscreteGustWind(const Eigen::Vector3d& steady_ned,
                                   const Eigen::Vector3d& amplitude_ned, double start,
                                   double duration)
    : steady_(steady_ned), amplitude_(amplitude_ned), start_(start), duration_(duration) {
  RequireFiniteVector("DiscreteGustWind", "steady_ned", steady_);
  RequireFiniteVector("DiscreteGustWind", "amplitude_ned", amplitude_);
  common::RequireFinite("DiscreteGustWind", "start", start, "s");
  common::RequirePositive("DiscreteGustWind", "duration", duration, "s");
}

Eigen::Vector3d DiscreteGustWind::VelocityAt(double t, const Eigen::Vector3d&) const {
  const double tau = t - start_;
  if (tau <= 0.0 || tau >= duration_) return steady_;
  const double shape = 0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * tau / duration_));
  return steady_ + shape * amplitude_;
}

}  // namespace heliguard::dynamics
