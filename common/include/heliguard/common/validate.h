// The "WHO.field = value is out of range: must be RANGE" errors every parameter check of
// heliguard throws (std::invalid_argument), in one place.
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>

namespace heliguard::common {

/// A number as the errors print it: up to 10 significant digits.
inline std::string FormatNumber(double value) {
  std::ostringstream out;
  out.precision(10);
  out << value;
  return out.str();
}

/// Throws "who.field = value[ unit] is out of range: must be range".
[[noreturn]] inline void FailRange(std::string_view who, std::string_view field, double value, std::string_view unit,
                                   std::string_view range) {
  std::string text(who);
  text += '.';
  text += field;
  text += " = " + FormatNumber(value);
  if (!unit.empty()) (text += ' ') += unit;
  text += " is out of range: must be ";
  text += range;
  throw std::invalid_argument(text);
}

/// FailRange unless `ok`; `range` says what was required ("finite and > 0 m/s").
inline void Require(bool ok, std::string_view who, std::string_view field, double value, std::string_view range) {
  if (!ok) FailRange(who, field, value, "", range);
}

inline void RequirePositive(std::string_view who, std::string_view field, double value, std::string_view unit) {
  if (!(std::isfinite(value) && value > 0.0)) FailRange(who, field, value, unit, "finite and > 0");
}

inline void RequireNonNegative(std::string_view who, std::string_view field, double value, std::string_view unit) {
  if (!(std::isfinite(value) && value >= 0.0)) FailRange(who, field, value, unit, "finite and >= 0");
}

inline void RequireFinite(std::string_view who, std::string_view field, double value, std::string_view unit) {
  if (!std::isfinite(value)) FailRange(who, field, value, unit, "finite");
}

inline void RequireInRange(std::string_view who, std::string_view field, double value, std::string_view unit, double lo,
                           double hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    FailRange(who, field, value, unit, "in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  }
}

}  // namespace heliguard::common
