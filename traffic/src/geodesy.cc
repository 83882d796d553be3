// LocalNed over GeographicLib's LocalCartesian (east-north-up), the only user of GeographicLib.
#include <heliguard/traffic/geodesy.h>

#include <GeographicLib/LocalCartesian.hpp>

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace heliguard::traffic {
namespace {

void Check(bool ok, const char* what, const char* field, double value, const char* range) {
  if (ok) return;
  std::ostringstream text;
  text.precision(10);
  text << what << "." << field << " = " << value << " is out of range: must be " << range;
  throw std::invalid_argument(text.str());
}

bool LatitudeInRange(double v) { return std::isfinite(v) && std::abs(v) <= 90.0; }
bool LongitudeInRange(double v) { return std::isfinite(v) && std::abs(v) <= 180.0; }
// Beyond this the tangent frame means nothing for air traffic.
bool HeightInRange(double v) { return std::isfinite(v) && std::abs(v) <= 1e5; }

}  // namespace

void ValidateGeodetic(const Geodetic& p, const char* what) {
  Check(LatitudeInRange(p.latitude_deg), what, "latitude_deg", p.latitude_deg, "finite, in [-90, 90] deg");
  Check(LongitudeInRange(p.longitude_deg), what, "longitude_deg", p.longitude_deg, "finite, in [-180, 180] deg");
  Check(HeightInRange(p.height_m), what, "height_m", p.height_m, "finite, in [-100000, 100000] m");
}

bool GeodeticInRange(const Geodetic& p) {
  return LatitudeInRange(p.latitude_deg) && LongitudeInRange(p.longitude_deg) && HeightInRange(p.height_m);
}

LocalNed::LocalNed(const Geodetic& reference) : reference_(reference) {
  ValidateGeodetic(reference, "LocalNed reference");
  frame_ = std::make_unique<GeographicLib::LocalCartesian>(reference.latitude_deg, reference.longitude_deg,
                                                           reference.height_m);
}

LocalNed::~LocalNed() = default;
LocalNed::LocalNed(const LocalNed& other)
    : reference_(other.reference_), frame_(std::make_unique<GeographicLib::LocalCartesian>(*other.frame_)) {}
LocalNed& LocalNed::operator=(const LocalNed& other) {
  if (this != &other) {
    reference_ = other.reference_;
    frame_ = std::make_unique<GeographicLib::LocalCartesian>(*other.frame_);
  }
  return *this;
}

Eigen::Vector3d LocalNed::ToNed(const Geodetic& p) const {
  ValidateGeodetic(p, "LocalNed::ToNed position");
  double east = 0.0, north = 0.0, up = 0.0;
  frame_->Forward(p.latitude_deg, p.longitude_deg, p.height_m, east, north, up);
  return {north, east, -up};
}

Geodetic LocalNed::ToGeodetic(const Eigen::Vector3d& ned) const {
  if (!ned.allFinite()) throw std::invalid_argument("LocalNed::ToGeodetic: position is not finite");
  Geodetic p;
  frame_->Reverse(ned.y(), ned.x(), -ned.z(), p.latitude_deg, p.longitude_deg, p.height_m);
  return p;
}

}  // namespace heliguard::traffic
