// Counts calls of the global operator new (replaced in allocation_counter.cpp) so that tests can
// check that hot paths do not allocate once warmed up.
#pragma once

#include <cstdint>

namespace cellwatch::testing {

std::uint64_t allocation_count();

}  // namespace cellwatch::testing
