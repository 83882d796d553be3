// Private helpers that build the "field = value is out of range" errors of dynamics/.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace heliguard::dynamics::internal {

inline std::string Format(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

[[noreturn]] inline void Fail(const char* who, const char* field, double value, const char* unit,
                              const std::string& range) {
  throw std::invalid_argument(std::string(who) + "." + field + " = " + Format(value) + " " + unit +
                              " is out of range: must be " + range);
}

inline void RequirePositive(const char* who, const char* field, double value, const char* unit) {
  if (!(std::isfinite(value) && value > 0.0)) Fail(who, field, value, unit, "finite and > 0");
}

inline void RequireNonNegative(const char* who, const char* field, double value, const char* unit) {
  if (!(std::isfinite(value) && value >= 0.0)) Fail(who, field, value, unit, "finite and >= 0");
}

inline void RequireFinite(const char* who, const char* field, double value, const char* unit) {
  if (!std::isfinite(value)) Fail(who, field, value, unit, "finite");
}

inline void RequireInRange(const char* who, const char* field, double value, const char* unit,
                           double lo, double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    Fail(who, field, value, unit, "in [" + Format(lo) + ", " + Format(hi) + "]");
  }
}

}  // namespace heliguard::dynamics::internal
