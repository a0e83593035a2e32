#pragma once
// Planning one robot of a scenario, as `wenn plan` and Python's `wenn.plan` do: its
// C-space, the SAPF field over it, steepest descent to a holonomic path (section
// 4.6.1) and, for a car-like robot, the Reeds-Shepp path (section 4.6.2); the field and
// the paths go to the run file when there is one. The callers print or return it.
#include "wenn/planning/carlike.hpp"
#include "wenn/planning/holonomic.hpp"
#include "wenn/tools/memory.hpp"
#include "wenn/tools/simulate.hpp"
#include "wenn/tools/status.hpp"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace wenn::tools {

/// The memory guard of planning: the largest C-space of the scenario's settings, before
/// anything is built. input_error naming the scenario's file when it does not fit.
void check_plan_memory(const planning::problem& pr, const memory_limit& max_memory);

struct carlike_result {
  planning::carlike_options options;
  planning::carlike_path path;
  std::vector<double> samples; ///< K x 4 (sample_rows), when found
  double seconds = 0;
  plan_status status; ///< found, or no_carlike_path with the converter's why
};

struct robot_plan {
  std::string name; ///< "robot_1", ...: the run file's field and path group
  planning::cspace cs;
  std::unique_ptr<sapf::sapf_field> field;
  field_meta meta; ///< as written to the run file
  run_result result;
  index_t free_neurons = 0;
  double cspace_seconds = 0, field_seconds = 0;
  /// The holonomic path's: found, or why there is none (start_in_collision,
  /// goal_in_collision, not_connected; cancelled when the field's run was).
  plan_status status;
  std::vector<index_t> cells;        ///< the path's cells
  std::vector<double> rows;          ///< K x 3, world units and radians
  std::optional<carlike_result> car; ///< for `kinematics carlike` with a holonomic path
};

/// How a robot's field is made, run and descended: in this process (robot_plan::field
/// holds it whole), or over MPI ranks, each rank its slab of rows (simulate_mpi.hpp,
/// robot_slab_solver).
struct robot_solver {
  /// Makes the field over p.cs, runs it (into `writer`, and `log` when given): p.meta,
  /// free_neurons, result (after a cancelled run nothing else) and field_seconds set; the
  /// start cell's activation returned, the same on every rank.
  std::function<std::int32_t(robot_plan& p, const execution_context& ctx, stepper_mode mode,
                             run_file_writer* writer, const field_runner& runner,
                             reserved_log* log)>
      run;
  /// The steepest descent from the start over the field `run` made (planning::descend).
  std::function<std::vector<index_t>(robot_plan& p)> descend;
};

/// A robot's field in this process.
robot_solver solve_robot_here();

/// The attributes of robot p's field (make_field_meta), then its C-space's world units.
field_meta robot_field_meta(const planning::cspace& cs, stepper_mode mode, int threads);

/// Plans robot r of sc on `ctx` with stepper `mode`. With `writer`, its field (and the
/// paths found) are written to it; `log` (if set) also receives every wavefront, and
/// the writer reads them from it. When the runner's run is cancelled, result.status says so and
/// nothing after the field was done (the field's entry in the writer stays unfinished: do not
/// commit).
robot_plan plan_robot(const planning::problem& pr, std::size_t r, const execution_context& ctx,
                      stepper_mode mode, run_file_writer* writer, const field_runner& runner,
                      reserved_log* log = nullptr, const robot_solver& solver = solve_robot_here());

} // namespace wenn::tools
