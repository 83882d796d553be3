// Validation of the Dormand-Prince options (kept out of the header template).
#include <heliguard/automaton/dormand_prince.h>

#include <heliguard/common/validate.h>

#include <sstream>

namespace heliguard::automaton {
namespace {

void Require(bool ok, const char* field, double value, const char* range) {
  common::Require(ok, "DormandPrinceOptions", field, value, range);
}

}  // namespace

void DormandPrinceOptions::Validate() const {
  Require(relative_tolerance > 0.0 && std::isfinite(relative_tolerance), "relative_tolerance",
          relative_tolerance, "finite and > 0");
  Require(absolute_tolerance > 0.0 && std::isfinite(absolute_tolerance), "absolute_tolerance",
          absolute_tolerance, "finite and > 0");
  Require(min_step > 0.0 && std::isfinite(min_step), "min_step", min_step, "finite and > 0 s");
  Require(max_step >= min_step, "max_step", max_step, ">= min_step");
  Require(safety > 0.0 && safety < 1.0, "safety", safety, "in (0, 1)");
  Require(min_factor > 0.0 && min_factor < 1.0, "min_factor", min_factor, "in (0, 1)");
  Require(max_factor > 1.0 && std::isfinite(max_factor), "max_factor", max_factor,
          "finite and > 1");
}

}  // namespace heliguard::automaton
