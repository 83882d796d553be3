// The sliding-mode attitude law against the plant: with the surfaces at zero the controller's
// equivalent control must produce exactly the commanded Euler-angle accelerations. This checks
// the Euler-rate map, its derivative term and the cancelled model terms (gyroscopic, rotor,
// drag) in one go, signs included.
#include <heliguard/control/sliding_mode.h>
#include <heliguard/dynamics/quadrotor_plant.h>

#include <gtest/gtest.h>

#include <random>

namespace heliguard::control {
namespace {

// Euler rates W(Theta) omega of a state.
Eigen::Vector3d EulerRates(const dynamics::QuadrotorState& x) {
  const double phi = x[dynamics::kAttitudeIndex], theta = x[dynamics::kAttitudeIndex + 1];
  const Eigen::Vector3d w = dynamics::BodyRates(x);
  const double a = w[1] * std::sin(phi) + w[2] * std::cos(phi);
  return {w[0] + a * std::tan(theta), w[1] * std::cos(phi) - w[2] * std::sin(phi),
          a / std::cos(theta)};
}

TEST(SlidingModeAttitudeTest, EquivalentControlGivesTheCommandedEulerAccelerations) {
  const dynamics::QuadrotorParams p;
  const dynamics::QuadrotorPlant plant(p);
  const SlidingModeAttitudeController ctrl(p, AttitudeControllerGains{});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-0.8, 0.8), rate(-2.0, 2.0), acc(-20.0, 20.0);
  for (int i = 0; i < 200; ++i) {
    dynamics::QuadrotorState x = dynamics::RestState();
    dynamics::Attitude(x) << angle(rng), angle(rng), 3.0 * angle(rng);
    dynamics::BodyRates(x) << rate(rng), rate(rng), rate(rng);
    // Reference on the current state, so that e = edot = s = 0 and only the equivalent
    // control is left; the commanded Euler acceleration is then the reference's.
    AttitudeReference ref;
    ref.angles = dynamics::Attitude(x);
    ref.rates = EulerRates(x);
    ref.accelerations << acc(rng), acc(rng), acc(rng);
    const double omega = 150.0 * angle(rng);  // rotor-speed sum, rad/s
    const Eigen::Vector3d u = ctrl.Compute(x, ref, omega);
    dynamics::PlantInput in;
    in.u << p.HoverThrust(), u;
    in.rotor_speed_sum = omega;
    dynamics::QuadrotorState xdot;
    plant.Derivative(x, in, xdot);
    // d/dt of the Euler rates along the flow, by central differences: O(eps^2) ~ 1e-10 error.
    constexpr double kEps = 1e-5;
    const Eigen::Vector3d euler_acc =
        (EulerRates(x + kEps * xdot) - EulerRates(x - kEps * xdot)) / (2.0 * kEps);
    EXPECT_LT((euler_acc - ref.accelerations).cwiseAbs().maxCoeff(), 1e-5) << "sample " << i;
  }
}

}  // namespace
}  // namespace heliguard::control
