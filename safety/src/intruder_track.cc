// Constant-velocity Kalman filter for ADS-B tracks.
#include <heliguard/safety/intruder_track.h>

#include <heliguard/common/validate.h>

#include <Eigen/LU>

#include <algorithm>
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
  Require(innovation_gate > 0.0, "innovation_gate", innovation_gate, "> 0 (infinity: no gate)");
  Require(std::isfinite(velocity_tolerance) && velocity_tolerance > 0.0, "velocity_tolerance", velocity_tolerance,
          "finite and > 0 m/s");
  Require(std::isfinite(velocity_window) && velocity_window > 0.0, "velocity_window", velocity_window,
          "finite and > 0 s");
}

IntruderTrack::IntruderTrack(const TrackParams& params, std::uint32_t address)
    : params_(params), address_(address) {
  params_.Validate();
}

void IntruderTrack::Predict(Estimate& e, double dt) const {
  if (dt <= 0.0) return;
  // x <- F x, P <- F P F' + Q for F = [I dt I; 0 I] and white acceleration of density q.
  e.x.head<2>() += dt * e.x.tail<2>();
  Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
  f(0, 2) = f(1, 3) = dt;
  const double q = params_.acceleration_psd;
  Eigen::Matrix4d noise = Eigen::Matrix4d::Zero();
  for (int i = 0; i < 2; ++i) {
    noise(i, i) = q * dt * dt * dt / 3.0;
    noise(i, i + 2) = noise(i + 2, i) = q * dt * dt / 2.0;
    noise(i + 2, i + 2) = q * dt;
  }
  e.p = f * e.p * f.transpose() + noise;
  e.t += dt;
}

IntruderTrack::Estimate IntruderTrack::Start(const Eigen::Vector4d& z, double t) const {
  const double sp2 = params_.position_sigma * params_.position_sigma;
  const double sv2 = params_.velocity_sigma * params_.velocity_sigma;
  return {t, z, Eigen::Vector4d(sp2, sp2, sv2, sv2).asDiagonal()};
}

bool IntruderTrack::Correct(Estimate& e, const Eigen::Vector4d& z) const {
  const double sp2 = params_.position_sigma * params_.position_sigma;
  const double sv2 = params_.velocity_sigma * params_.velocity_sigma;
  // H = I: innovation y = z - x, S = P + R, K = P S^-1.
  const Eigen::Matrix4d s_inv = (e.p + Eigen::Matrix4d(Eigen::Vector4d(sp2, sp2, sv2, sv2).asDiagonal())).inverse();
  const Eigen::Vector4d y = z - e.x;
  if (!(y.dot(s_inv * y) <= params_.innovation_gate)) return false;
  const Eigen::Matrix4d k = e.p * s_inv;
  e.x += k * y;
  e.p = (Eigen::Matrix4d::Identity() - k) * e.p;
  e.p = 0.5 * (e.p + e.p.transpose());
  return true;
}

ReportOutcome IntruderTrack::Update(const dynamics::AdsbReport& r) {
  velocity_flag_raised_ = false;
  const double t_meas = params_.latency_mode == LatencyMode::kPropagateByAge ? r.time_of_applicability
                                                                              : r.time_of_receipt;
  const bool finite = std::isfinite(t_meas) && r.position_ned.allFinite() && r.velocity_ned.allFinite();
  if (r.address != address_ || !finite || t_meas <= last_measured_) {
    ++skipped_;
    return ReportOutcome::kSkipped;
  }
  const Eigen::Vector4d z(r.position_ned.x(), r.position_ned.y(), r.velocity_ned.x(), r.velocity_ned.y());
  last_measured_ = t_meas;
  if (!initialized_) {
    track_ = Start(z, t_meas);
    initialized_ = true;
  } else {
    Predict(track_, t_meas - track_.t);
    if (!Correct(track_, z)) {
      ++rejected_;
      if (has_candidate_) {
        Predict(candidate_, t_meas - candidate_.t);
        if (Correct(candidate_, z)) {
          track_ = candidate_;
          has_candidate_ = false;
          ++restarts_;
          last_receipt_ = r.time_of_receipt;
          ++used_;
          KeepVertical(r, t_meas);
          CheckVelocity(t_meas, z);
          return ReportOutcome::kRestarted;
        }
      }
      candidate_ = Start(z, t_meas);
      has_candidate_ = true;
      return ReportOutcome::kRejected;
    }
  }
  has_candidate_ = false;
  last_receipt_ = r.time_of_receipt;
  ++used_;
  KeepVertical(r, t_meas);
  CheckVelocity(t_meas, z);
  return ReportOutcome::kUsed;
}

void IntruderTrack::KeepVertical(const dynamics::AdsbReport& r, double t) {
  vertical_t_ = t;
  vertical_z_ = r.position_ned.z();
  vertical_rate_ = r.velocity_ned.z();
  pressure_altitude_ = r.pressure_altitude;
  if (r.emitter_category != dynamics::kEmitterNoInformation) emitter_category_ = r.emitter_category;
}

void IntruderTrack::CheckVelocity(double t, const Eigen::Vector4d& z) {
  history_[static_cast<std::size_t>(history_next_)] = {t, z};
  history_next_ = (history_next_ + 1) % kHistory;
  history_size_ = std::min(history_size_ + 1, kHistory);
  // Over the reports of the window, newest first: the reported velocity's mean (trapezoidal,
  // exact for a velocity that changes linearly between reports) and the displacement.
  int n = 1;
  const Used* later = &history_[static_cast<std::size_t>((history_next_ - 1 + kHistory) % kHistory)];
  Eigen::Vector2d integral = Eigen::Vector2d::Zero();
  for (int k = 1; k < history_size_; ++k) {
    const Used& u = history_[static_cast<std::size_t>((history_next_ - 1 - k + kHistory) % kHistory)];
    if (t - u.t > params_.velocity_window) break;
    integral += 0.5 * (later->t - u.t) * (later->z.tail<2>() + u.z.tail<2>());
    later = &u;
    ++n;
  }
  const double span = t - later->t;
  if (n < 3 || span < 0.5 * params_.velocity_window) return;  // too little to tell: the flag stays
  const Eigen::Vector2d mean = integral / span;
  const Eigen::Vector2d moved = (z.head<2>() - later->z.head<2>()) / span;
  const double noise = 6.0 * std::sqrt(2.0) * params_.position_sigma / span +
                       6.0 * params_.velocity_sigma / std::sqrt(static_cast<double>(n));
  velocity_mismatch_ = std::max(0.0, (moved - mean).norm() - noise);
  const bool inconsistent = velocity_mismatch_ > params_.velocity_tolerance;
  velocity_flag_raised_ = inconsistent && !velocity_inconsistent_;
  if (velocity_flag_raised_) ++velocity_flags_;
  velocity_inconsistent_ = inconsistent;
}

double IntruderTrack::PositionSigmaAt(double t) const {
  const double dt = std::max(0.0, t - track_.t);
  const double q = params_.acceleration_psd;
  // Trace of the position block of F P F' + Q, per axis, as a radius.
  double var = 0.0;
  for (int i = 0; i < 2; ++i) {
    var += track_.p(i, i) + 2.0 * dt * track_.p(i, i + 2) + dt * dt * track_.p(i + 2, i + 2) + q * dt * dt * dt / 3.0;
  }
  return std::sqrt(0.5 * var);
}

}  // namespace heliguard::safety
