// DSC waypoint controller.
#include <heliguard/control/position_controller.h>

#include <algorithm>
#include <cmath>

#include <heliguard/common/validate.h>
#include <heliguard/dynamics/sin_cos.h>

namespace heliguard::control {

void PositionControllerParams::Validate() const {
  using common::RequireNonNegative;
  using common::RequirePositive;
  constexpr const char* kWho = "PositionControllerParams";
  RequirePositive(kWho, "cruise_speed", cruise_speed, "m/s");
  RequirePositive(kWho, "max_vertical_speed", max_vertical_speed, "m/s");
  RequirePositive(kWho, "position_gain", position_gain, "1/s");
  RequirePositive(kWho, "velocity_gain", velocity_gain, "1/s");
  RequireNonNegative(kWho, "velocity_integral_gain", velocity_integral_gain, "1/s^2");
  RequirePositive(kWho, "integral_limit", integral_limit, "m/s^2");
  RequirePositive(kWho, "velocity_filter_time", velocity_filter_time, "s");
  RequirePositive(kWho, "attitude_filter_time", attitude_filter_time, "s");
  RequirePositive(kWho, "vertical_gain", vertical_gain, "1/s");
  RequirePositive(kWho, "vertical_filter_time", vertical_filter_time, "s");
  RequirePositive(kWho, "max_vertical_acceleration", max_vertical_acceleration, "m/s^2");
  if (!(thrust_margin > 0.0 && thrust_margin <= 1.0)) {
    common::FailRange(kWho, "thrust_margin", thrust_margin, "", "in (0, 1]");
  }
  if (!(max_tilt > 0.0 && max_tilt <= 1.4)) {
    common::FailRange(kWho, "max_tilt", max_tilt, "rad", "in (0, 1.4]");
  }
}

DscPositionController::DscPositionController(const dynamics::QuadrotorParams& quad,
                                             const PositionControllerParams& params, double dt)
    : quad_(quad), params_(params), dt_(dt) {
  quad_.Validate();
  params_.Validate();
  tan_max_tilt_ = std::tan(params_.max_tilt);
  common::RequirePositive("DscPositionController", "dt", dt, "s");
  // A DSC filter discretised with forward Euler is stable only for dt < 2 tau; ask for margin.
  const double fastest = std::min({params_.velocity_filter_time, params_.attitude_filter_time,
                                   params_.vertical_filter_time});
  if (dt > 0.5 * fastest) {
    common::FailRange("DscPositionController", "dt", dt, "s",
                   "at most half the shortest filter time constant (" +
                       common::FormatNumber(0.5 * fastest) + " s)");
  }
}

void DscPositionController::Reset(const dynamics::QuadrotorState& x, const Eigen::Vector2d& disturbance) {
  velocity_filter_ = dynamics::Velocity(x).head<2>();
  velocity_integral_.setZero();
  if (params_.velocity_integral_gain > 0.0) {
    velocity_integral_ = -disturbance / params_.velocity_integral_gain;
    const double bound = params_.integral_limit / params_.velocity_integral_gain;
    const double n = velocity_integral_.norm();
    if (n > bound) velocity_integral_ *= bound / n;
  }
  angle_filter_ = dynamics::Attitude(x);
  z_ref_ = x[dynamics::kPositionIndex + 2];
  z_rate_ref_ = x[dynamics::kVelocityIndex + 2];
}

void DscPositionController::SetTarget(const Eigen::Vector3d& waypoint_ned, double yaw) {
  for (int i = 0; i < 3; ++i) {
    common::RequireFinite("DscPositionController", "waypoint", waypoint_ned[i], "m");
  }
  common::RequireFinite("DscPositionController", "yaw", yaw, "rad");
  target_ = waypoint_ned;
  target_yaw_ = yaw;
}

const PositionControlOutput& DscPositionController::Update(const dynamics::QuadrotorState& x) {
  const PositionControllerParams& P = params_;
  const Eigen::Vector2d p = dynamics::Position(x).head<2>();
  const Eigen::Vector2d v = dynamics::Velocity(x).head<2>();

  // Vertical reference: rate-limited first order, DSC-filtered rate.
  const double z_rate_cmd = std::clamp(P.vertical_gain * (target_[2] - z_ref_),
                                       -P.max_vertical_speed, P.max_vertical_speed);
  const double z_acc_ref =
      std::clamp((z_rate_cmd - z_rate_ref_) / P.vertical_filter_time,
                 -P.max_vertical_acceleration, P.max_vertical_acceleration);
  out_.altitude = {z_ref_, z_rate_ref_, z_acc_ref};

  // Surface 1 and its DSC filter.
  Eigen::Vector2d v_bar = -P.position_gain * (p - target_.head<2>());
  const double speed = v_bar.norm();
  if (speed > P.cruise_speed) v_bar *= P.cruise_speed / speed;
  const Eigen::Vector2d v_ref_dot = (v_bar - velocity_filter_) / P.velocity_filter_time;

  // Tilt and thrust limits at vertical equilibrium: |a_h| <= f_z tan(max_tilt) and
  // |a_h|^2 + f_z^2 <= (margin Tmax / m)^2.
  // f_z is the vertical specific force the thrust must supply, vertical drag included.
  const double drag_per_mass = quad_.translational_drag / quad_.mass;
  const double f_z = std::max(quad_.gravity - z_acc_ref - drag_per_mass * x[dynamics::kVelocityIndex + 2],
                              0.2 * quad_.gravity);

  // Surface 2.
  const Eigen::Vector2d e2 = v - velocity_filter_;
  Eigen::Vector2d acc = v_ref_dot - P.velocity_gain * e2 -
                        P.velocity_integral_gain * velocity_integral_ + drag_per_mass * v;
  const double f_max = P.thrust_margin * quad_.MaxThrust() / quad_.mass;
  const double acc_max = std::min(f_z * tan_max_tilt_,
                                  std::sqrt(std::max(f_max * f_max - f_z * f_z, 0.0)));
  const double acc_norm = acc.norm();
  out_.tilt_limited = acc_norm > acc_max;
  if (out_.tilt_limited) {
    acc *= acc_max / acc_norm;
  } else if (P.velocity_integral_gain > 0.0) {
    velocity_integral_ += dt_ * e2;
    const double bound = P.integral_limit / P.velocity_integral_gain;
    const double n = velocity_integral_.norm();
    if (n > bound) velocity_integral_ *= bound / n;
  }

  // Acceleration to attitude in the yaw frame.
  const double psi = x[dynamics::kAttitudeIndex + 2];
  const auto [s, c] = dynamics::SinCosOf(psi);
  const double ax = c * acc[0] + s * acc[1];
  const double ay = -s * acc[0] + c * acc[1];
  // f_z > 0, so atan2(-ax, f_z) = atan(-ax / f_z), and cos of it is f_z / |(ax, f_z)|.
  const double theta_cmd = std::atan(-ax / f_z);
  const double cos_theta_cmd = f_z / std::sqrt(ax * ax + f_z * f_z);
  const double phi_cmd = std::atan(ay * cos_theta_cmd / f_z);
  Eigen::Vector3d angle_rate;
  angle_rate[0] = (phi_cmd - angle_filter_[0]) / P.attitude_filter_time;
  angle_rate[1] = (theta_cmd - angle_filter_[1]) / P.attitude_filter_time;
  angle_rate[2] = WrapAngle(target_yaw_ - angle_filter_[2]) / P.attitude_filter_time;
  out_.attitude.angles = angle_filter_;
  out_.attitude.rates = angle_rate;
  out_.attitude.accelerations.setZero();
  out_.velocity_reference = velocity_filter_;
  out_.acceleration_command = acc;
  out_.desired_thrust = quad_.mass * std::sqrt(acc.squaredNorm() + f_z * f_z);

  // Advance the filters (forward Euler at the controller period).
  velocity_filter_ += dt_ * v_ref_dot;
  angle_filter_ += dt_ * angle_rate;
  angle_filter_[2] = WrapAngle(angle_filter_[2]);
  z_rate_ref_ += dt_ * z_acc_ref;
  z_ref_ += dt_ * z_rate_ref_;
  return out_;
}

void PredictReturn(const dynamics::QuadrotorParams& quad, const PositionControllerParams& params,
                   const Eigen::Vector2d& position, const Eigen::Vector2d& velocity, const Eigen::Vector2d& force,
                   const Eigen::Vector2d& waypoint, const Eigen::Vector2d& disturbance, const ReturnModel& model,
                   PredictedReturn& out) {
  constexpr const char* kWho = "ReturnModel";
  common::RequireNonNegative(kWho, "response_time", model.response_time, "s");
  common::RequirePositive(kWho, "step", model.step, "s");
  common::RequirePositive(kWho, "sample_period", model.sample_period, "s");
  common::RequirePositive(kWho, "horizon", model.horizon, "s");
  const PositionControllerParams& P = params;
  const double drag_per_mass = quad.translational_drag / quad.mass;
  const double f_z = quad.gravity;  // level flight
  const double f_max = P.thrust_margin * quad.MaxThrust() / quad.mass;
  const double acc_max = std::min(f_z * std::tan(P.max_tilt), std::sqrt(std::max(f_max * f_max - f_z * f_z, 0.0)));
  // Reset(): the filter at the current velocity, the integral at the disturbance given.
  Eigen::Vector2d filter = velocity, integral = Eigen::Vector2d::Zero();
  const double bound = P.integral_limit / std::max(P.velocity_integral_gain, 1e-300);
  if (P.velocity_integral_gain > 0.0) {
    integral = -disturbance / P.velocity_integral_gain;
    if (integral.norm() > bound) integral *= bound / integral.norm();
  }
  // The plant: v' = f - (ct/m) (v - w), and in steady flight the estimate is -(ct/m) w.
  Eigen::Vector2d p = position, v = velocity, f = force;
  const double lag = model.response_time > 0.0 ? 1.0 - std::exp(-model.step / model.response_time) : 1.0;
  const long per_sample = std::max(1L, std::lround(model.sample_period / model.step));
  const long steps = std::lround(model.horizon / model.step);
  out.count = 0;
  out.settled = -1;
  for (long k = 0; k <= steps && out.count < PredictedReturn::kCapacity; ++k) {
    Eigen::Vector2d v_bar = -P.position_gain * (p - waypoint);
    if (v_bar.norm() > P.cruise_speed) v_bar *= P.cruise_speed / v_bar.norm();
    const Eigen::Vector2d v_ref_dot = (v_bar - filter) / P.velocity_filter_time;
    const Eigen::Vector2d e2 = v - filter;
    Eigen::Vector2d acc = v_ref_dot - P.velocity_gain * e2 - P.velocity_integral_gain * integral + drag_per_mass * v;
    const bool limited = acc.norm() > acc_max;
    if (limited) {
      acc *= acc_max / acc.norm();
    } else if (P.velocity_integral_gain > 0.0) {
      integral += model.step * e2;
      if (integral.norm() > bound) integral *= bound / integral.norm();
    }
    const Eigen::Vector2d v_dot = f - drag_per_mass * v - disturbance;
    if (k % per_sample == 0) {
      out.samples[static_cast<std::size_t>(out.count)] = {static_cast<double>(k) * model.step, p, v};
      if (out.settled < 0 && (v - v_bar).norm() <= PredictedReturn::kSettledSpeed && !limited &&
          v_dot.norm() <= PredictedReturn::kSettledAcceleration) {
        out.settled = out.count;
      }
      ++out.count;
    }
    filter += model.step * v_ref_dot;
    p += model.step * v;
    v += model.step * v_dot;
    f += lag * (acc - f);
  }
  if (out.settled < 0) out.settled = out.count;
}

Eigen::Vector2d HorizontalSpecificForce(const dynamics::QuadrotorState& x, double gravity) {
  const double phi = x[dynamics::kAttitudeIndex], theta = x[dynamics::kAttitudeIndex + 1];
  const double psi = x[dynamics::kAttitudeIndex + 2];
  const auto [sf, cf] = dynamics::SinCosOf(phi);
  const auto [st, ct] = dynamics::SinCosOf(theta);
  const auto [sp, cp] = dynamics::SinCosOf(psi);
  // The body z axis in NED (ZYX angles); the thrust is along -z and holds g vertically.
  const Eigen::Vector2d z_ne(cp * st * cf + sp * sf, sp * st * cf - cp * sf);
  return -gravity / std::max(ct * cf, 1e-6) * z_ne;
}

}  // namespace heliguard::control
