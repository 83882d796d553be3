// The 12-element quadrotor state vector and named views into it.
#pragma once

#include <Eigen/Core>

namespace heliguard::dynamics {

/// Quadrotor state, NED world frame W and FRD body frame B (x forward, y right, z down):
///   [0..2]  X, Y, Z      position in W, m (Z < 0 above the origin)
///   [3..5]  phi, theta, psi  ZYX Euler angles (roll, pitch, yaw) of B in W, rad
///   [6..8]  VX, VY, VZ   velocity in W, m/s
///   [9..11] p, q, r      angular velocity of B in B, rad/s
using QuadrotorState = Eigen::Matrix<double, 12, 1>;

inline constexpr Eigen::Index kPositionIndex = 0;
inline constexpr Eigen::Index kAttitudeIndex = 3;
inline constexpr Eigen::Index kVelocityIndex = 6;
inline constexpr Eigen::Index kBodyRateIndex = 9;

/// Position view (m), writable.
inline auto Position(QuadrotorState& x) { return x.segment<3>(kPositionIndex); }
inline auto Position(const QuadrotorState& x) { return x.segment<3>(kPositionIndex); }
/// Euler angles view [roll, pitch, yaw] (rad).
inline auto Attitude(QuadrotorState& x) { return x.segment<3>(kAttitudeIndex); }
inline auto Attitude(const QuadrotorState& x) { return x.segment<3>(kAttitudeIndex); }
/// Velocity view (m/s).
inline auto Velocity(QuadrotorState& x) { return x.segment<3>(kVelocityIndex); }
inline auto Velocity(const QuadrotorState& x) { return x.segment<3>(kVelocityIndex); }
/// Body angular velocity view (rad/s).
inline auto BodyRates(QuadrotorState& x) { return x.segment<3>(kBodyRateIndex); }
inline auto BodyRates(const QuadrotorState& x) { return x.segment<3>(kBodyRateIndex); }

/// A state at rest at `position_ned` (m), level, yaw `yaw` (rad).
inline QuadrotorState RestState(const Eigen::Vector3d& position_ned = Eigen::Vector3d::Zero(),
                                double yaw = 0.0) {
  QuadrotorState x = QuadrotorState::Zero();
  Position(x) = position_ned;
  x[kAttitudeIndex + 2] = yaw;
  return x;
}

}  // namespace heliguard::dynamics
