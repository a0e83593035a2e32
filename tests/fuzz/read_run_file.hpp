#pragma once
// Everything the run-file reader offers, read once: the attributes, the scenario, every
// field and every path. Each read is tried on its own, so that one refused early (such
// as a text attribute) does not hide the others. The fuzz target and the damage tests of
// test_run_file_check share it: what they read must be the same.
#include "wenn/engine/errors.hpp"
#include "wenn/runfile/run_file.hpp"

#include <filesystem>
#include <optional>

namespace wenn::fuzz {

/// The reads of `file` that were refused (run_file_error or input_error); any other
/// exception propagates, as a finding.
inline int read_run_file(const std::filesystem::path& file) {
  int refused = 0;
  auto attempt = [&](auto&& read) {
    try {
      read();
    } catch (const run_file_error&) {
      ++refused;
    } catch (const input_error&) {
      ++refused;
    }
  };
  std::optional<run_file_reader> rd;
  attempt([&] { rd.emplace(file); });
  if (!rd) return refused;
  attempt([&] { (void)rd->format_version(); });
  attempt([&] { (void)rd->wenn_version(); });
  attempt([&] { (void)rd->command_line(); });
  attempt([&] { (void)rd->scenario(); });
  attempt([&] {
    for (const auto& name : rd->field_names()) {
      attempt([&] { (void)rd->read_field(name); });
      attempt([&] { (void)rd->read_array("paths/" + name + "/holonomic"); });
    }
  });
  return refused;
}

} // namespace wenn::fuzz
