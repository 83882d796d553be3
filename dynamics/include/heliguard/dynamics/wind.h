// Wind models: the air velocity the plant's translational drag acts against.
#pragma once

#include <Eigen/Core>

namespace heliguard::dynamics {

/// Air velocity field, NED, m/s. Implementations must be cheap and allocation-free: the closed
/// loop samples the wind once per integration step (held over the step).
class WindModel {
 public:
  virtual ~WindModel() = default;
  /// Air velocity at time `t` (s) and position `position_ned` (m), m/s.
  virtual Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d& position_ned) const = 0;
};

/// A constant wind; the paper's Fig. 6 uses (-10, -10, 0) m/s.
class ConstantWind final : public WindModel {
 public:
  /// Throws std::invalid_argument if a component is not finite.
  explicit ConstantWind(const Eigen::Vector3d& velocity_ned = Eigen::Vector3d::Zero());
  Eigen::Vector3d VelocityAt(double, const Eigen::Vector3d&) const override { return velocity_; }

 private:
  Eigen::Vector3d velocity_;
};

/// A steady wind plus one discrete "1 - cosine" gust (the shape of MIL-F-8785C's discrete gust):
/// from `start` (s) for `duration` (s) the gust adds amplitude * (1 - cos(2 pi tau/duration)) / 2,
/// peaking at `amplitude` (NED, m/s) halfway through.
class DiscreteGustWind final : public WindModel {
 public:
  /// Throws std::invalid_argument if a vector is not finite or duration <= 0.
  DiscreteGustWind(const Eigen::Vector3d& steady_ned, const Eigen::Vector3d& amplitude_ned,
                   double start, double duration);
  Eigen::Vector3d VelocityAt(double t, const Eigen::Vector3d&) const override;

 private:
  Eigen::Vector3d steady_;
  Eigen::Vector3d amplitude_;
  double start_;
  double duration_;
};

}  // namespace heliguard::dynamics
