// A fresh, empty directory per test, named after it, for the files a test writes.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace pneumo::test {

inline std::filesystem::path FreshTestDir(const std::string& prefix) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  auto dir = std::filesystem::temp_directory_path() /
             (prefix + "_" + info->test_suite_name() + "_" + info->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace pneumo::test
