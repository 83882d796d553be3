// Eq. (2): translational and rotational dynamics of the quadrotor.
#include <heliguard/dynamics/quadrotor_plant.h>

#include <heliguard/dynamics/sin_cos.h>

#include <cmath>

namespace heliguard::dynamics {

QuadrotorPlant::QuadrotorPlant(const QuadrotorParams& params)
    : params_(params), mixer_(params) {
  params_.Validate();
  inv_mass_ = 1.0 / params_.mass;
  inertia_ = {params_.inertia_x, params_.inertia_y, params_.inertia_z};
  inv_inertia_ = inertia_.cwiseInverse();
}

void QuadrotorPlant::Derivative(const QuadrotorState& x, const PlantInput& in,
                                QuadrotorState& xdot) const {
  const double phi = x[kAttitudeIndex];
  const double theta = x[kAttitudeIndex + 1];
  const double psi = x[kAttitudeIndex + 2];
  const auto [sphi, cphi] = SinCosOf(phi);
  const auto [sth, cth] = SinCosOf(theta);
  const auto [spsi, cpsi] = SinCosOf(psi);
  const double p = x[kBodyRateIndex], q = x[kBodyRateIndex + 1], r = x[kBodyRateIndex + 2];

  // Position.
  xdot.segment<3>(kPositionIndex) = x.segment<3>(kVelocityIndex);

  // Euler rates from body rates.
  const double a = q * sphi + r * cphi;
  const double inv_cth = 1.0 / cth;
  xdot[kAttitudeIndex] = p + a * sth * inv_cth;
  xdot[kAttitudeIndex + 1] = q * cphi - r * sphi;
  xdot[kAttitudeIndex + 2] = a * inv_cth;

  // Translation: the thrust -U1 along body z, i.e. -U1 times the third column of R_BW.
  const double u1 = in.u[0];
  const Eigen::Vector3d body_z{cpsi * sth * cphi + spsi * sphi, spsi * sth * cphi - cpsi * sphi,
                               cth * cphi};
  const double ct = params_.translational_drag;
  xdot.segment<3>(kVelocityIndex) =
      inv_mass_ * (-ct * (x.segment<3>(kVelocityIndex) - in.wind_ned) - u1 * body_z);
  xdot[kVelocityIndex + 2] += params_.gravity;

  // Rotation.
  const double ix = inertia_[0], iy = inertia_[1], iz = inertia_[2];
  const double gyro = params_.rotor_inertia * in.rotor_speed_sum;
  const double cr = params_.rotational_drag;
  const double l = params_.arm_length;
  xdot[kBodyRateIndex] =
      inv_inertia_[0] * ((iy - iz) * q * r - q * gyro - cr * p * std::abs(p) + in.u[1] * l);
  xdot[kBodyRateIndex + 1] =
      inv_inertia_[1] * ((iz - ix) * p * r + p * gyro - cr * q * std::abs(q) + in.u[2] * l);
  xdot[kBodyRateIndex + 2] =
      inv_inertia_[2] * ((ix - iy) * p * q - cr * r * std::abs(r) + in.u[3]);
}

void QuadrotorPlant::HeldMotorsDerivative(double t, const QuadrotorState& x, const Eigen::Vector4d& motor_speeds,
                                          const WindModel* wind, QuadrotorState& xdot) const {
  const Eigen::Vector3d w = wind ? wind->VelocityAt(t, Position(x)) : Eigen::Vector3d::Zero();
  Derivative(x, InputFromMotors(motor_speeds, w), xdot);
}

PlantInput QuadrotorPlant::InputFromMotors(const Eigen::Vector4d& motor_speeds,
                                           const Eigen::Vector3d& wind_ned) const {
  PlantInput in;
  in.u = mixer_.Mix(motor_speeds);
  in.rotor_speed_sum = MotorMixer::RotorSpeedSum(motor_speeds);
  in.wind_ned = wind_ned;
  return in;
}

Eigen::Matrix3d RotationBodyToWorld(const Eigen::Vector3d& euler) {
  const auto [sphi, cphi] = SinCosOf(euler[0]);
  const auto [sth, cth] = SinCosOf(euler[1]);
  const auto [spsi, cpsi] = SinCosOf(euler[2]);
  Eigen::Matrix3d r;
  r << cpsi * cth, cpsi * sth * sphi - spsi * cphi, cpsi * sth * cphi + spsi * sphi,  //
      spsi * cth, spsi * sth * sphi + cpsi * cphi, spsi * sth * cphi - cpsi * sphi,   //
      -sth, cth * sphi, cth * cphi;
  return r;
}

}  // namespace heliguard::dynamics
