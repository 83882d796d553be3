// Counts calls to the global operator new, to prove that hot paths do not allocate.
#pragma once

#include <cstddef>

namespace heliguard::testing {

/// Number of global operator new calls made by this process so far (every thread).
std::size_t AllocationCount();

}  // namespace heliguard::testing
