// Consumer of the installed package: hovers the quadrotor for a second and checks it stayed put;
// builds a guarded set and converts a geodetic point (GeographicLib), so that every
// private dependency of the static libraries is linked through the package's imported targets.
#include <heliguard/campaign/campaign.h>
#include <heliguard/reach/guarded_set.h>
#include <heliguard/sim/closed_loop.h>
#include <heliguard/traffic/geodesy.h>

#include <cmath>
#include <cstdio>

int main() {
  heliguard::sim::ClosedLoopQuadrotor sim{heliguard::dynamics::QuadrotorParams{}};
  sim.Reset(heliguard::dynamics::RestState({0, 0, -10}));
  sim.SetWaypoint({0, 0, -10});
  sim.AdvanceTo(1.0);
  const double drift = (heliguard::dynamics::Position(sim.state()) - Eigen::Vector3d(0, 0, -10)).norm();
  const heliguard::reach::GuardedSet set(heliguard::reach::AvoidSet(10.0, 20.0), 50.0, 0.5, 5.0);
  const heliguard::traffic::LocalNed frame({48.0, 11.0, 500.0});
  const double up = -frame.ToNed({48.0, 11.0, 510.0}).z();
  std::printf("consumer: hover drift after 1 s = %.3g m, guarded set %.0f m^2, 10 m up = %.3f m\n", drift, set.area(), up);
  return drift < 1e-6 && set.area() > 0.0 && std::abs(up - 10.0) < 1e-6 ? 0 : 1;
}
