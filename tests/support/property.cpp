#include "tests/support/property.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>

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

std::mt19937_64 test_rng() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "none";
  std::uint64_t seed = std::hash<std::string>{}(name);
  if (const char* s = std::getenv("CELLWATCH_SEED")) seed ^= std::strtoull(s, nullptr, 10);
  return std::mt19937_64(seed);
}

std::string source_path(const std::string& relative) {
  const char* root = std::getenv("CELLWATCH_SOURCE_DIR");
  return std::string(root ? root : CELLWATCH_SOURCE_DIR_DEFAULT) + "/" + relative;
}

}  // namespace cellwatch::testing
