#pragma once
// A fresh, empty directory for the running test, named after its suite and its name:
// under `ctest -j` two tests of the same name in different suites never share one. The
// same test's directory is emptied on its next run, so /tmp does not fill up.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace wenn::test {

inline std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = "wenn_test_";
  name += info->test_suite_name();
  name += '_';
  name += info->name();
  const std::filesystem::path p = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

} // namespace wenn::test
