#pragma once
// What the run-file tests (test_run_file, test_run_file_check) share: a fresh directory
// per test (test_temp_dir.hpp), the metadata of a small field, and an SAPF event run
// written to a file.
#include "wenn/engine/run.hpp"
#include "wenn/engine/shape.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"

#include "../test_temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace wenn::test {

inline field_meta meta_for(const shape& s, const std::string& mode, index_t goal, int order = 1) {
  field_meta m = make_field_meta(s, order, mode, 2, goal, grid_axes(s.rank(), true));
  m.cell_size.assign(static_cast<std::size_t>(s.rank()), 0.5);
  m.first_centre.assign(static_cast<std::size_t>(s.rank()), 0.25);
  return m;
}

// An SAPF event run on occupancy occ towards goal, on `threads` threads, written to
// file with its log compressed by c or not.
inline void write_event_run(const std::filesystem::path& file, const shape& s,
                            const std::vector<std::uint8_t>& occ, index_t goal,
                            wavefront_compression c, int threads) {
  sapf::sapf_field f(s, 1);
  sapf::map_cspace(f, occ, goal);
  run_file_writer w(file, "wenn test", {c});
  auto& fw = w.begin_field("map", meta_for(s, "event", goal), occ);
  run_options opt;
  opt.mode = stepper_mode::event;
  opt.sink = &fw;
  run(f, execution_context(threads), opt);
  finish_field(fw, f);
  w.commit();
}

} // namespace wenn::test
