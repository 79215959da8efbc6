// Counts heap allocations of this process so that tests and benches can check that hot paths do
// not allocate once warmed up. With glibc and without a sanitizer, every call of the malloc family
// counts (operator new, TBB and Embree included: they all end in malloc); under a sanitizer, which
// owns malloc, only the global operator new (replaced here) counts.
#pragma once

#include <cstdint>

namespace cellwatch::testing {

std::uint64_t allocation_count();
// True when allocation_count() sees every malloc, not only operator new.
bool counts_every_malloc();

}  // namespace cellwatch::testing
