// Sliding-mode attitude and altitude laws.
#include <heliguard/control/sliding_mode.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <heliguard/common/validate.h>
#include <heliguard/dynamics/sin_cos.h>

namespace heliguard::control {
namespace {

double Sat(double v) { return std::clamp(v, -1.0, 1.0); }

}  // namespace

void SlidingModeGains::Validate(const char* who) const {
  common::RequirePositive(who, "lambda", lambda, "1/s");
  common::RequirePositive(who, "k", k, "1/s^2 (times the unit of the error)");
  common::RequirePositive(who, "boundary", boundary, "1/s (times the unit of the error)");
}

double WrapAngle(double angle) {
  // Fast path: controllers call this every tick with angles that are almost always in range.
  if (angle >= -std::numbers::pi && angle < std::numbers::pi) return angle;
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::fmod(angle + std::numbers::pi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  a -= std::numbers::pi;
  return a >= std::numbers::pi ? a - kTwoPi : a;  // rounding can land exactly on +pi
}

SlidingModeAttitudeController::SlidingModeAttitudeController(const dynamics::QuadrotorParams& params,
                                                             const AttitudeControllerGains& gains)
    : params_(params), gains_(gains) {
  params_.Validate();
  gains_.roll.Validate("AttitudeControllerGains.roll");
  gains_.pitch.Validate("AttitudeControllerGains.pitch");
  gains_.yaw.Validate("AttitudeControllerGains.yaw");
  lambda_ = {gains_.roll.lambda, gains_.pitch.lambda, gains_.yaw.lambda};
  k_ = {gains_.roll.k, gains_.pitch.k, gains_.yaw.k};
  inv_boundary_ = {1.0 / gains_.roll.boundary, 1.0 / gains_.pitch.boundary,
                   1.0 / gains_.yaw.boundary};
}

Eigen::Vector3d SlidingModeAttitudeController::Compute(const dynamics::QuadrotorState& x,
                                                       const AttitudeReference& ref,
                                                       double rotor_speed_sum) const {
  const double phi = x[dynamics::kAttitudeIndex], theta = x[dynamics::kAttitudeIndex + 1];
  const auto [sphi, cphi] = dynamics::SinCosOf(phi);
  const auto [sth, cth] = dynamics::SinCosOf(theta);
  const double inv_cth = 1.0 / cth;
  const double tth = sth * inv_cth;
  const Eigen::Vector3d w = dynamics::BodyRates(x);
  const double p = w[0], q = w[1], r = w[2];

  // Euler rates Thetadot = W omega, and the part of Thetaddot that does not depend on omegadot:
  // (d/dt W) omega at fixed omega.
  const double a = q * sphi + r * cphi;
  const double b = q * cphi - r * sphi;
  const Eigen::Vector3d euler_rate{p + a * tth, b, a * inv_cth};
  const double phid = euler_rate[0], thd = euler_rate[1];
  const double inv_cth2 = inv_cth * inv_cth;
  const Eigen::Vector3d wdot_w{b * phid * tth + a * thd * inv_cth2, -a * phid,
                               b * phid * inv_cth + a * sth * thd * inv_cth2};

  Eigen::Vector3d e = dynamics::Attitude(x) - ref.angles;
  e[2] = WrapAngle(e[2]);
  const Eigen::Vector3d edot = euler_rate - ref.rates;
  const Eigen::Vector3d s = edot + lambda_.cwiseProduct(e);
  Eigen::Vector3d euler_acc;
  for (int i = 0; i < 3; ++i) {
    euler_acc[i] = ref.accelerations[i] - lambda_[i] * edot[i] - k_[i] * Sat(s[i] * inv_boundary_[i]);
  }

  // omegadot = W^-1 (Thetaddot - Wdot omega); W^-1 = [1 0 -sth; 0 cphi sphi cth; 0 -sphi cphi cth].
  const Eigen::Vector3d v = euler_acc - wdot_w;
  const Eigen::Vector3d wdot{v[0] - sth * v[2], cphi * v[1] + sphi * cth * v[2],
                             -sphi * v[1] + cphi * cth * v[2]};

  const double ix = params_.inertia_x, iy = params_.inertia_y, iz = params_.inertia_z;
  const double gyro = params_.rotor_inertia * rotor_speed_sum;
  const double cr = params_.rotational_drag;
  // tau = I omegadot + omega x I omega + omega x (Ir Omega e3) + cr omega |omega|.
  const double tx = ix * wdot[0] - (iy - iz) * q * r + q * gyro + cr * p * std::abs(p);
  const double ty = iy * wdot[1] - (iz - ix) * p * r - p * gyro + cr * q * std::abs(q);
  const double tz = iz * wdot[2] - (ix - iy) * p * q + cr * r * std::abs(r);
  const double l = params_.arm_length;
  return {tx / l, ty / l, tz};
}

SlidingModeAltitudeController::SlidingModeAltitudeController(const dynamics::QuadrotorParams& params,
                                                             const SlidingModeGains& gains)
    : params_(params), gains_(gains) {
  params_.Validate();
  gains_.Validate("AltitudeControllerGains");
  max_thrust_ = params_.MaxThrust();
}

double SlidingModeAltitudeController::Compute(const dynamics::QuadrotorState& x,
                                              const AltitudeReference& ref) const {
  const double e = x[dynamics::kPositionIndex + 2] - ref.z;
  const double vz = x[dynamics::kVelocityIndex + 2];
  const double edot = vz - ref.z_rate;
  const double s = edot + gains_.lambda * e;
  const double z_acc = ref.z_acceleration - gains_.lambda * edot -
                       gains_.k * Sat(s / gains_.boundary);
  // VZdot = g - (ct VZ + U1 cos(phi) cos(theta)) / m  (no vertical wind known to the controller).
  const double tilt =
      dynamics::SinCosOf(x[dynamics::kAttitudeIndex]).cos * dynamics::SinCosOf(x[dynamics::kAttitudeIndex + 1]).cos;
  // Below ~72 deg of combined tilt, the vertical component is too small to divide by safely.
  const double vertical = std::max(tilt, 0.3);
  const double u1 =
      (params_.mass * (params_.gravity - z_acc) - params_.translational_drag * vz) / vertical;
  return std::clamp(u1, 0.0, max_thrust_);
}

}  // namespace heliguard::control
