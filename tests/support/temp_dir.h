// A fresh, empty directory per running test, named after it (GoogleTest's current test).
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace cellwatch::testing {

// Removed first if left over from an earlier run of the same test in the same process id.
inline std::string temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir = std::filesystem::temp_directory_path() / ("cellwatch_" + std::string(info->test_suite_name()) + "_" +
                                                             info->name() + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace cellwatch::testing
