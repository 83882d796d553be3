// A traffic record's velocity over ground (private to the live library: the ownship's and the
// traffic's reports are read alike).
#pragma once

#include <heliguard/traffic/record.h>

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <optional>

namespace heliguard::live {

/// m/s NED from the record's ground speed and track (its vertical rate, positive up, for the
/// down component; 0 without one); empty without both a ground speed and a track.
inline std::optional<Eigen::Vector3d> GroundVelocity(const traffic::TrafficRecord& r) {
  if (!r.ground_speed_mps || !r.track_deg) return std::nullopt;
  const double course = *r.track_deg * std::numbers::pi / 180.0;
  return Eigen::Vector3d(*r.ground_speed_mps * std::cos(course), *r.ground_speed_mps * std::sin(course),
                         -r.vertical_rate_mps.value_or(0.0));
}

}  // namespace heliguard::live
