#pragma once
// `wenn plan`'s last phase for several robots (section 4.6.3): tools::coordinate (the
// coordination field, its schedule, both in the run file) and its summary.
#include "wenn/engine/execution.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/tools/coordinate.hpp"

#include <string>
#include <vector>

namespace wenn::cli {

/// Coordinates `paths` (one per robot, robot order) into `writer` and prints the
/// summary. Returns exit_ok, exit_no_path (no schedule: the robots named on stderr) or
/// exit_interrupted (nothing said yet). Throws input_error (exit 2) before allocating a
/// space that would not fit in memory (--max-memory, `max_memory`).
int coordinate(run_file_writer& writer, const scenario::scenario& sc,
               std::vector<coordination::robot_path> paths, stepper_mode mode,
               const execution_context& ctx, const std::string& max_memory);

} // namespace wenn::cli
