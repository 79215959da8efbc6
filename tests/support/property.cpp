#include "tests/support/property.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>

namespace cellwatch::testing {

int property_cases(int release_cases) {
#ifdef NDEBUG
  double n = release_cases;
#else
  double n = std::max(10, release_cases / 10);
#endif
  if (const char* s = std::getenv("CELLWATCH_PROPERTY_SCALE")) n *= std::max(0.0, std::atof(s));
  return std::max(1, static_cast<int>(n));
}

std::uint64_t property_seed() {
  const char* s = std::getenv("CELLWATCH_PROPERTY_SEED");
  return s ? std::strtoull(s, nullptr, 10) : 0;
}

namespace {
std::uint64_t test_seed() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  return std::hash<std::string>{}(name) ^ property_seed();
}
// splitmix64's finaliser: neighbouring scene indices give unrelated seeds.
std::uint64_t mix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}
}  // namespace

std::mt19937_64 test_rng() { return std::mt19937_64(test_seed()); }

std::mt19937_64 case_rng(int k) { return std::mt19937_64(mix(test_seed() ^ mix(static_cast<std::uint64_t>(k)))); }

bool property_case_selected(int k) {
  if (const char* s = std::getenv("CELLWATCH_PROPERTY_CASE")) return std::atoi(s) == k;
  // "i/n": this process runs every n-th scene from scene i (long soak runs on several cores).
  if (const char* s = std::getenv("CELLWATCH_PROPERTY_SHARD")) {
    int i = 0, n = 1;
    if (std::sscanf(s, "%d/%d", &i, &n) == 2 && n > 0) return k % n == i;
  }
  return true;
}

std::string case_label(int k) {
  return "scene " + std::to_string(k) + " (rerun alone: CELLWATCH_PROPERTY_SEED=" + std::to_string(property_seed()) +
         " CELLWATCH_PROPERTY_CASE=" + std::to_string(k) + ")";
}

std::string source_path(const std::string& relative) {
  const char* root = std::getenv("CELLWATCH_SOURCE_DIR");
  return std::string(root ? root : CELLWATCH_SOURCE_DIR_DEFAULT) + "/" + relative;
}

}  // namespace cellwatch::testing
