#pragma once
// `wenn plan`'s last phase for several robots (section 4.6.3): the coordination space of
// their paths as a WENN field, its schedule, and both in the run file.
#include "wenn/coordination/coordination.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/run_file.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/scenario/scenario.hpp"

#include <string>
#include <vector>

namespace wenn::cli {

/// The sample spacing of the coordination space: the scenario's coordination_spacing,
/// else a tenth of the smallest robot's smaller side (of its bounding box in its frame).
double coordination_spacing(const scenario::scenario& sc);

/// Builds the diagram of `paths` (one per robot, robot order), runs its field with
/// `mode`, finds the schedule and writes field, resampled paths and /schedule to
/// `writer`; prints the summary. Returns exit_ok, exit_no_path (no schedule: the robots
/// named) or exit_interrupted. Throws input_error (exit 2) before allocating a space
/// that would not fit in memory (--max-memory, `max_memory`).
int coordinate(run_file_writer& writer, const scenario::scenario& sc,
               const std::vector<coordination::robot_path>& paths, stepper_mode mode,
               const execution_context& ctx, const std::string& max_memory);

} // namespace wenn::cli
