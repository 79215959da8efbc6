// Shared helpers for property tests: case counts that scale with the build type, seeded RNG, and
// paths to the source tree's data.
#pragma once

#include <cstdint>
#include <random>
#include <string>

namespace cellwatch::testing {

// `release_cases` in optimised builds, a tenth of it (at least 10) in Debug builds. The
// environment variable CELLWATCH_PROPERTY_SCALE multiplies the count (e.g. 10 for a soak run).
int property_cases(int release_cases);

// A deterministic generator per test: seeded from the test's full name and CELLWATCH_SEED (if set).
std::mt19937_64 test_rng();

// Absolute path of a file in the source tree (from CELLWATCH_SOURCE_DIR, set by ctest).
std::string source_path(const std::string& relative);

}  // namespace cellwatch::testing
