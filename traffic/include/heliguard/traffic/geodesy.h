// WGS-84 geodetic positions to and from a local north-east-down frame about a reference point.
#pragma once

#include <Eigen/Core>

#include <memory>

namespace GeographicLib {
class LocalCartesian;
}

namespace heliguard::traffic {

/// A geodetic position on the WGS-84 ellipsoid.
struct Geodetic {
  double latitude_deg = 0.0;   ///< [-90, 90]
  double longitude_deg = 0.0;  ///< [-180, 180]
  double height_m = 0.0;       ///< above the ellipsoid (see TrafficRecord::altitude_m)
};

/// The local tangent frame at a reference point, NED (x north, y east, z down), metres; exact
/// on the ellipsoid (GeographicLib's LocalCartesian, no flat-earth approximation).
class LocalNed {
 public:
  /// Throws std::invalid_argument naming a coordinate that is not finite or out of range.
  explicit LocalNed(const Geodetic& reference);
  ~LocalNed();
  LocalNed(const LocalNed& other);
  LocalNed& operator=(const LocalNed& other);

  /// Throws std::invalid_argument for a position out of range.
  Eigen::Vector3d ToNed(const Geodetic& p) const;
  Geodetic ToGeodetic(const Eigen::Vector3d& ned) const;
  const Geodetic& reference() const { return reference_; }

 private:
  Geodetic reference_;
  std::unique_ptr<GeographicLib::LocalCartesian> frame_;
};

/// Throws std::invalid_argument naming `what` if `p` is not finite or out of range.
void ValidateGeodetic(const Geodetic& p, const char* what);
/// Whether ValidateGeodetic would accept `p` (latitude within 90 deg, longitude within 180 deg,
/// height within 100 km of the ellipsoid, all finite), without throwing.
bool GeodeticInRange(const Geodetic& p);

}  // namespace heliguard::traffic
