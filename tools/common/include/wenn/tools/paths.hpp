#pragma once
// Where a plan's paths lie in a run file (docs/RUN_FILE.md, "/paths"): the layout is the
// planning tools', written through the run file's generic arrays.
#include "wenn/runfile/run_file.hpp"

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace wenn::tools {

/// /paths/<robot>/<kind>: K x `columns` rows (x, y, theta, then any more columns, such as
/// a car's direction of travel), with text attributes (name, value) on the dataset, such
/// as the motion model a planner guarantees between rows. Rows that do not fill whole
/// rows of `columns` are a logic_error.
void write_path(run_file_writer& w, const std::string& robot, const std::string& kind,
                std::span<const double> rows,
                std::vector<std::pair<std::string, std::string>> text_attributes = {},
                std::size_t columns = 3);

/// The rows of /paths/<robot>/<kind> (K x 3, or K x 4 for `carlike`), if present.
std::optional<std::vector<double>> read_path(const run_file_reader& r, const std::string& robot,
                                             const std::string& kind);

} // namespace wenn::tools
