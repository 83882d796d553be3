// Eq. (1) mixing and the prioritised inverse.
#include <heliguard/dynamics/motor_mixer.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace heliguard::dynamics {

MotorMixer::MotorMixer(const QuadrotorParams& params)
    : kf_(params.thrust_coefficient),
      km_(params.torque_coefficient),
      inv_kf_(1.0 / params.thrust_coefficient),
      inv_km_(1.0 / params.torque_coefficient),
      w2max_(params.max_motor_speed * params.max_motor_speed) {
  params.Validate();
}

ControlInputs MotorMixer::Mix(const Eigen::Vector4d& w) const {
  const Eigen::Vector4d s = w.array().square();
  return {kf_ * (s[0] + s[1] + s[2] + s[3]), kf_ * (s[1] - s[3]), kf_ * (s[0] - s[2]),
          km_ * (s[0] - s[1] + s[2] - s[3])};
}

MotorCommand MotorMixer::Allocate(const ControlInputs& desired) const {
  // Work in squared motor speeds: T = U1/kf, A = U2/kf, B = U3/kf, C = U4/km, so that
  //   s1 = T/4 + C/4 + B/2,  s3 = T/4 + C/4 - B/2,  s2 = T/4 - C/4 + A/2,  s4 = T/4 - C/4 - A/2,
  // each of which must lie in [0, S] with S = wmax^2.
  if (!desired.allFinite()) {
    // NaN would slip through every clamp below; it means an upstream fault (e.g. a controller
    // at pitch = 90 deg), which must not become silent motor speeds.
    std::ostringstream msg;
    msg << "MotorMixer::Allocate: desired U = [" << desired.transpose()
        << "] is out of range: every component must be finite";
    throw std::invalid_argument(msg.str());
  }
  MotorCommand cmd;
  const double S = w2max_;
  const double t_want = desired[0] * inv_kf_;
  double T = std::clamp(t_want, 0.0, 4.0 * S);
  const double a_want = desired[1] * inv_kf_;
  const double b_want = desired[2] * inv_kf_;
  const double A = std::clamp(a_want, -S, S);
  const double B = std::clamp(b_want, -S, S);
  const double c_want = desired[3] * inv_km_;
  double C = std::clamp(c_want, -2.0 * S, 2.0 * S);
  cmd.roll_pitch_limited = A != a_want || B != b_want;

  // Pair (1, 3) spreads +-|B|/2 about c1 = base + C/4 and pair (2, 4) +-|A|/2 about
  // c2 = base - C/4, so some yaw C exists iff base = (c1 + c2)/2 lies in [h, S - h] with
  // h = (|A| + |B|)/4 <= S/2: never empty. Thrust moves only when base is outside it.
  const double h = 0.25 * (std::abs(A) + std::abs(B));
  const double base = std::clamp(0.25 * T, h, S - h);
  T = 4.0 * base;
  cmd.thrust_limited = T != t_want;

  // Yaw takes what is left: C/4 within the intersection of the four motors' ranges.
  const double ha = 0.5 * std::abs(A);
  const double hb = 0.5 * std::abs(B);
  const double c_lo = std::max(-(base - hb), -(S - base - ha));
  const double c_hi = std::min(S - base - hb, base - ha);
  C = 4.0 * std::clamp(0.25 * C, c_lo, c_hi);
  cmd.yaw_limited = C != c_want;

  Eigen::Vector4d s{base + 0.25 * C + 0.5 * B, base - 0.25 * C + 0.5 * A,
                    base + 0.25 * C - 0.5 * B, base - 0.25 * C - 0.5 * A};
  // Round-off can leave -1e-13; motor speeds are real.
  s = s.cwiseMax(0.0).cwiseMin(S);
  cmd.motor_speeds = s.cwiseSqrt();
  cmd.applied = {kf_ * T, kf_ * A, kf_ * B, km_ * C};
  return cmd;
}

}  // namespace heliguard::dynamics
