// Constant-velocity Kalman filter for ADS-B tracks.
#include <heliguard/safety/intruder_track.h>

#include <heliguard/common/validate.h>

#include <Eigen/LU>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heliguard::safety {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  common::Require(ok, "TrackParams", field, value, range);
}

}  // namespace

void TrackParams::Validate() const {
  Require(std::isfinite(position_sigma) && position_sigma > 0.0, "position_sigma", position_sigma, "finite and > 0 m");
  Require(std::isfinite(velocity_sigma) && velocity_sigma > 0.0, "velocity_sigma", velocity_sigma, "finite and > 0 m/s");
  Require(std::isfinite(acceleration_psd) && acceleration_psd >= 0.0, "acceleration_psd", acceleration_psd,
          "finite and >= 0 m^2/s^3");
  Require(std::isfinite(stale_after) && stale_after > 0.0, "stale_after", stale_after, "finite and > 0 s");
}

IntruderTrack::IntruderTrack(const TrackParams& params, std::uint32_t address)
    : params_(params), address_(address) {
  params_.Validate();
}

void IntruderTrack::Predict(double dt) {
  if (dt <= 0.0) return;
  // x <- F x, P <- F P F' + Q for F = [I dt I; 0 I] and white acceleration of density q.
  x_.head<2>() += dt * x_.tail<2>();
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  const double q = params_.acceleration_psd;
  Eigen::Matrix4d noise = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i) {
    noise(i, i) = q * dt * dt * dt / 3.0;
    noise(i, i + 2) = noise(i + 2, i) = q * dt * dt / 2.0;
    noise(i + 2, i + 2) = q * dt;
  }
  p_ = f * p_ * f.transpose() + noise;
  t_ += dt;
}

bool IntruderTrack::Update(const dynamics::AdsbReport& r) {
  const double t_meas = params_.latency_mode == LatencyMode::kPropagateByAge ? r.time_of_applicability
                                                                              : r.time_of_receipt;
  const bool finite = std::isfinite(t_meas) && r.position_ned.allFinite() && r.velocity_ned.allFinite();
  if (r.address != address_ || !finite || t_meas <= last_measured_) {
    ++skipped_;
    return false;
  }
  const Eigen::Vector4d z(r.position_ned.x(), r.position_ned.y(), r.velocity_ned.x(), r.velocity_ned.y());
  const double sp2 = params_.position_sigma * params_.position_sigma;
  const double sv2 = params_.velocity_sigma * params_.velocity_sigma;
  const Eigen::Vector4d noise(sp2, sp2, sv2, sv2);
  if (!initialized_) {
    x_ = z;
    p_ = noise.asDiagonal();
    t_ = t_meas;
    initialized_ = true;
  } else {
    Predict(t_meas - t_);
    // H = I: K = P (P + R)^-1.
    const Eigen::Matrix4d s = p_ + Eigen::Matrix4d(noise.asDiagonal());
    const Eigen::Matrix4d k = p_ * s.inverse();
    x_ += k * (z - x_);
    p_ = (Eigen::Matrix4d::Identity() - k) * p_;
    p_ = 0.5 * (p_ + p_.transpose());
  }
  last_measured_ = t_meas;
  last_receipt_ = r.time_of_receipt;
  ++used_;
  return true;
}

double IntruderTrack::PositionSigmaAt(double t) const {
  const double dt = std::max(0.0, t - t_);
  const double q = params_.acceleration_psd;
  // Trace of the position block of F P F' + Q, per axis, as a radius.
  double var = 0.0;
  for (int i = 0; i < 2; ++i) {
    var += p_(i, i) + 2.0 * dt * p_(i, i + 2) + dt * dt * p_(i + 2, i + 2) + q * dt * dt * dt / 3.0;
  }
  return std::sqrt(0.5 * var);
}

}  // namespace heliguard::safety
