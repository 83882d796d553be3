// The fuzzers' property check: a property that does not hold is a crash libFuzzer reports.
#pragma once

namespace heliguard::fuzz {

inline void Require(bool ok) {
  if (!ok) __builtin_trap();
}

}  // namespace heliguard::fuzz
