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

// The seed of this run's case sequences: CELLWATCH_PROPERTY_SEED (decimal), 0 when unset. Every
// test's sequence derives from it and the test's full name, so another seed gives other cases.
std::uint64_t property_seed();

// A deterministic generator per test: seeded from the test's full name and property_seed().
std::mt19937_64 test_rng();

// Scene-by-scene property suites: scene k of a test has a generator of its own (from the test's
// name, the seed and k), so a failure reruns alone with CELLWATCH_PROPERTY_SEED=s
// CELLWATCH_PROPERTY_CASE=k (which makes property_case_selected true for scene k only). The
// failure message names both: case_label(k). CELLWATCH_PROPERTY_SHARD=i/n selects scenes
// k = i mod n (a soak run split over processes).
std::mt19937_64 case_rng(int k);
bool property_case_selected(int k);
std::string case_label(int k);

// Absolute path of a file in the source tree (from CELLWATCH_SOURCE_DIR, set by ctest).
std::string source_path(const std::string& relative);

}  // namespace cellwatch::testing
