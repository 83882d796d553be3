// Test helper: maneuvering-set tables small enough to solve in about a second.
#pragma once

#include <heliguard/reach/maneuvering_set.h>

namespace heliguard::test {

/// The default bounds (8 deg/s, 1.03 m/s^2, 2 s, a_max 14 m/s^2, r_min 20 m) on coarse tables:
/// cells of 0.5 r_min (10 m) and 0.5 sqrt(a_max r_min), intruders up to 30 m/s, ownship up to
/// 10 m/s, and a resolution allowance of 1.5 cells (15 m).
inline reach::ManeuveringSetParams CoarseManeuveringParams() {
  reach::ManeuveringSetParams p;
  p.max_speed = 30.0;
  p.max_own_speed = 10.0;
  p.cell = 0.5;
  p.velocity_cell = 0.5;
  p.resolution_allowance = 15.0;
  p.threads = 2;
  return p;
}

}  // namespace heliguard::test
