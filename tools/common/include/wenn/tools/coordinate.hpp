#pragma once
// Planning's last phase for several robots (section 4.6.3), as `wenn plan` and Python's
// `wenn.plan` both run it: each robot's path resampled, the coordination space of those
// paths as a WENN field, its schedule, and all of it in the run file when there is one.
// The callers print or return it.
#include "wenn/coordination/coordination.hpp"
#include "wenn/scenario/scenario.hpp"
#include "wenn/tools/plan.hpp"
#include "wenn/tools/simulate.hpp"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace wenn::tools {

/// Whether the robots of sc are coordinated: two or more, and `coordination` not off.
bool coordinated(const scenario::scenario& sc);

/// The sample spacing of the coordination space: the scenario's coordination_spacing,
/// else a tenth of the smallest robot's smaller side (of its bounding box in its frame).
double coordination_spacing(const scenario::scenario& sc);

/// Robot r's path as the coordination space samples it: its car-like path when it has
/// one (a car-like robot), else its holonomic rows. p must have a path. Its samples are
/// counted first: when they alone make a coordination space (the other robots at one
/// sample each) that would not fit under max_memory or the available memory, input_error
/// names coordination_spacing before they are allocated.
coordination::robot_path coordination_path(const scenario::scenario& sc, std::size_t r,
                                           const robot_plan& p, double spacing,
                                           const std::string& max_memory,
                                           const char* option = "--max-memory");

struct coordination_plan {
  std::vector<coordination::robot_path> paths; ///< one per robot, robot order
  /// Each path's samples as rows of x, y, theta in [0, 2 pi): /paths/robot_N/coordination.
  std::vector<std::vector<double>> path_rows;
  double spacing = 0;
  coordination::collision_test test = coordination::collision_test::circles;
  std::string dims; ///< the samples a path, e.g. "190 x 217 x 219"
  double cells = 0;
  std::string axes; ///< "robot_1,robot_2,..."
  int order = 1;    ///< how many robots may advance in one step
  std::unique_ptr<sapf::sapf_field> field;
  field_meta meta; ///< as written to the run file, cycles = the wavefronts
  run_result result;
  index_t free_neurons = 0;
  double build_seconds = 0, field_seconds = 0;
  coordination::schedule_result schedule;
  std::vector<double> poses;   ///< T x k x 3, /schedule (when found)
  std::vector<double> samples; ///< T x k sample indices, /schedule_samples (when found)
};

/// The coordination of `paths` (one per robot of sc): the memory guard (input_error
/// naming sc.source, before anything is allocated; `max_memory`/`option` as for
/// check_memory), the diagram, its field run by `runner` (into `writer` and `log` when
/// set), the schedule, and the resampled paths and /schedule written. When the run is
/// cancelled, result.status says so and nothing after the field was done (do not commit).
coordination_plan coordinate(const scenario::scenario& sc,
                             std::vector<coordination::robot_path> paths, stepper_mode mode,
                             const execution_context& ctx, run_file_writer* writer,
                             const field_runner& runner, reserved_log* log,
                             const std::string& max_memory, const char* option = "--max-memory");

} // namespace wenn::tools
