#pragma once
// Planning's last phase for several robots (section 4.6.3), as `wenn plan` and Python's
// `wenn.plan` both run it: each robot's path resampled, the coordination space of those
// paths as a WENN field, its schedule, and all of it in the run file when there is one.
// The callers print or return it.
#include "wenn/coordination/coordination.hpp"
#include "wenn/planning/problem.hpp"
#include "wenn/tools/memory.hpp"
#include "wenn/tools/plan.hpp"
#include "wenn/tools/simulate.hpp"

#include <deque>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace wenn::tools {

/// Whether the robots of sc are coordinated: two or more, and `coordination` not off.
bool coordinated(const planning::problem& pr);

/// The sample spacing of the coordination space: the scenario's coordination_spacing,
/// else a tenth of the smallest robot's smaller side (of its bounding box in its frame).
double coordination_spacing(const planning::problem& pr);

/// Robot r's path as the coordination space samples it: its car-like path when it has
/// one (a car-like robot), else its holonomic rows. p must have a path. Its samples are
/// counted first: when they alone make a coordination space (the other robots at one
/// sample each) that would not fit under max_memory or the available memory, input_error
/// names coordination_spacing before they are allocated.
coordination::robot_path coordination_path(const planning::problem& pr, std::size_t r,
                                           const robot_plan& p, double spacing,
                                           const memory_limit& max_memory);

/// One group of robots that can meet (coordination::coupled_groups) and its own
/// coordination field; a robot that meets no one is a group without a field.
struct coordination_group {
  std::vector<int> robots; ///< the scenario's robots, 0-based, ascending
  std::string axes;        ///< "robot_1,robot_3": the field's axes
  /// /fields/<name>: "coordination" when the scenario has one group with a field,
  /// else coordination_1, coordination_2, ... in group order; empty without a field.
  std::string field_name;
  std::string dims;           ///< cells an axis, e.g. "61 x 48"
  double cells = 0;           ///< of the space as planned (product of dims)
  double fine_cells = 0;      ///< one cell a sample
  std::vector<index_t> chunk; ///< per robot, samples a cell of a conflict stretch
  int order = 1;              ///< how many robots may advance in one step
  std::vector<coordination::axis_cells> axis_cells; ///< per robot of the group
  std::unique_ptr<sapf::sapf_field> field;
  field_meta meta; ///< as written to the run file, cycles = the wavefronts
  run_result result;
  reserved_log log; ///< every wavefront, when coordinate() was asked to keep them
  index_t free_neurons = 0;
  double build_seconds = 0, field_seconds = 0;
  coordination::schedule_result schedule; ///< over the group's samples, robots as in `robots`
};

struct coordination_plan {
  std::vector<coordination::robot_path> paths; ///< one per robot, robot order
  /// Each path's samples as rows of x, y, theta in [0, 2 pi): /paths/robot_N/coordination.
  std::vector<std::vector<double>> path_rows;
  double spacing = 0;
  coordination::collision_test test = coordination::collision_test::circles;
  std::string samples;    ///< the samples a path, e.g. "190 x 217 x 219"
  std::string axes;       ///< "robot_1,robot_2,...": every robot
  bool fine_axes = false; ///< one cell a sample (coordination_axes fine, or moves single)
  /// The coupled groups in order of their first robot; a deque, so that a field's log
  /// stays where its run file writer reads it.
  std::deque<coordination_group> groups;
  std::string groups_text; ///< "robot_1,robot_2;robot_3": the groups, /schedule's attribute
  double groups_seconds = 0;
  bool cancelled = false; ///< a field's run was cancelled: nothing after it was done
  /// Every robot's schedule side by side (when every group has one), or the first
  /// group's failure, robots numbered as the scenario's.
  coordination::schedule_result schedule;
  plan_status status;               ///< the schedule's: found, or why not and the robots
  std::vector<double> poses;        ///< T x k x 3, /schedule (when found)
  std::vector<double> samples_rows; ///< T x k sample indices, /schedule_samples (when found)
};

/// What a group's field is run with: coordinate()'s arguments.
struct group_field_options {
  stepper_mode mode = stepper_mode::event;
  const execution_context* ctx = nullptr;
  run_file_writer* writer = nullptr;
  const field_runner* runner = nullptr;
  bool keep_logs = false;
  bool back_up = false; ///< coordination_back_up on
  memory_limit max_memory;
  /// The memory guard's subject: "SCENARIO: the coordination space of 3 robots (...)".
  std::string space;
};

/// The memory guard of a coordination space of k robots and `cells` cells (the whole
/// space, what one path's samples alone make of it, or a rank's share): its neurons with
/// every neighbour of the field's neighbourhood, the diagram and the schedule's two bytes
/// of reachability a cell; the refusal names the setting that sizes it.
void check_coordination_space(const std::string& what, double cells, int k,
                              const memory_limit& max_memory);

/// How a group's field is made, run and descended: in this process (solve_group), or
/// over MPI ranks, each its slab of rows (simulate_mpi.hpp, slab_solver).
struct group_solver {
  /// Makes the field over the diagram `d` (given without its occupancy, which the solver
  /// makes: the whole of it, or a rank its rows), runs it into o.writer and descends it:
  /// G's free_neurons, result, field_seconds (and field and log where this process holds
  /// them) set, and the schedule over d's cells returned; after a cancelled run (G.result
  /// says so) nothing else.
  std::function<coordination::schedule_result(coordination_group& G, coordination::diagram& d,
                                              const group_field_options& o)>
      solve;
  /// The memory guard before the diagram is made, for a space of `cells` cells of k
  /// robots: check_coordination_space for all of them here; over ranks, for about a
  /// rank's share, every rank agreeing (tools::agree), whose solver then guards its exact
  /// slab.
  std::function<void(const std::string& what, double cells, int k, const memory_limit&)> guard =
      check_coordination_space;
};

/// A group solved in this process: the whole diagram, its field and schedule().
coordination::schedule_result solve_group(coordination_group& G, coordination::diagram& d,
                                          const group_field_options& o);

/// The coordination of `paths` (one per robot of sc): the coupled groups, then for each
/// group of two or more robots the memory guard (input_error naming pr.source, before
/// its field is allocated; `max_memory` as for check_memory), its diagram, its
/// field run by `runner` (into `writer`, and each group's log when `keep_logs`) and its
/// schedule (each group by `solver`); the groups' schedules side by side, and the resampled paths,
/// each robot's cells and /schedule written. When a run is cancelled, `cancelled` says so and
/// nothing after that field was done (do not commit).
coordination_plan coordinate(const planning::problem& pr,
                             std::vector<coordination::robot_path> paths, stepper_mode mode,
                             const execution_context& ctx, run_file_writer* writer,
                             const field_runner& runner, bool keep_logs,
                             const memory_limit& max_memory,
                             const group_solver& solver = {solve_group});

} // namespace wenn::tools
