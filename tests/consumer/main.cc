// Consumer of the installed package: hovers the quadrotor for a second and checks it stayed put.
#include <heliguard/safety/closed_loop.h>

#include <cstdio>

int main() {
  heliguard::safety::ClosedLoopQuadrotor sim{heliguard::dynamics::QuadrotorParams{}};
  sim.Reset(heliguard::dynamics::RestState({0, 0, -10}));
  sim.SetWaypoint({0, 0, -10});
  sim.AdvanceTo(1.0);
  const double drift = (heliguard::dynamics::Position(sim.state()) - Eigen::Vector3d(0, 0, -10)).norm();
  std::printf("consumer: hover drift after 1 s = %.3g m\n", drift);
  return drift < 1e-6 ? 0 : 1;
}
