#pragma once
// What the run-file tests (test_run_file, test_run_file_check) share: a fresh directory
// per test, and the metadata of a small field.
#include "wenn/engine/run_file.hpp"
#include "wenn/engine/shape.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace wenn::test {

// An empty directory named after the running test.
inline std::filesystem::path temp_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("wenn_test_run_file_" + std::string(info->name()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline field_meta meta_for(const shape& s, const std::string& mode, index_t goal) {
  field_meta m = make_field_meta(s, 1, mode, 2, goal, grid_axes(s.rank(), true));
  m.cell_size.assign(static_cast<std::size_t>(s.rank()), 0.5);
  m.first_centre.assign(static_cast<std::size_t>(s.rank()), 0.25);
  return m;
}

} // namespace wenn::test
