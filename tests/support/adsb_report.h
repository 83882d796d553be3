// Test helper: an ADS-B report of aircraft A00001 at 100 m altitude, with no latency.
#pragma once

#include <heliguard/dynamics/adsb_link.h>

#include <Eigen/Core>

namespace heliguard::test {

/// A report at time t (s) of `position` (m, north and east) and `velocity` (m/s, NE).
inline dynamics::AdsbReport Report(double t, const Eigen::Vector2d& position, const Eigen::Vector2d& velocity) {
  dynamics::AdsbReport r;
  r.address = 0xA00001;
  r.time_of_applicability = r.time_of_receipt = t;
  r.position_ned << position, -100.0;
  r.velocity_ned << velocity, 0.0;
  return r;
}

}  // namespace heliguard::test
