#pragma once
// The one planning loop of `wenn plan` and Python's `wenn.plan`: every robot of a
// scenario planned (plan_robot), then, for several robots that all have a path, their
// coordination (coordinate), then the run file committed. What differs between the front
// ends (the progress line and Ctrl-C of the command line, the GIL and signal checks of
// Python, the summary printed or the objects returned) is a plan_observer.
#include "wenn/tools/coordinate.hpp"
#include "wenn/tools/plan.hpp"

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace wenn::tools {

struct plan_options {
  stepper_mode mode = stepper_mode::event;
  int threads = 0; ///< 0: all cores
  /// The run file to write; empty for none.
  std::filesystem::path out;
  std::string command_line; ///< the run file's command_line attribute
  run_file_options file_options;
  memory_limit max_memory;
  /// Keep every field's wavefront log in memory (each robot's `log`, each group's).
  bool keep_logs = false;
};

/// What a front end does while a scenario is planned; every hook runs on the planning
/// thread, in order.
class plan_observer {
public:
  virtual ~plan_observer() = default;
  /// How each field is run (a progress line; Python's GIL and Ctrl-C checks).
  virtual field_runner runner() = 0;
  /// How each robot's field is made, run and descended (over MPI ranks: each rank its
  /// slab).
  virtual robot_solver robot_field_solver() { return solve_robot_here(); }
  /// How each coordination group's field is made, run and descended (over MPI ranks:
  /// each rank its slab).
  virtual group_solver coordination_solver() { return {solve_group}; }
  /// A stop asked between phases (the command line's Ctrl-C): checked after each robot
  /// and before the commit. A cancelled field run stops the loop as well.
  virtual bool interrupted() { return false; }
  /// Robot `p` planned (its field done, its paths when found).
  virtual void robot_planned(const robot_plan&) {}
  /// Several robots to coordinate, but not every one has a path.
  virtual void no_coordination() {}
  /// The coordination of several robots done (found or not).
  virtual void coordinated(const coordination_plan&) {}
};

/// One robot's plan and the wavefront log its field's run file entry reads in place.
struct planned_robot {
  robot_plan plan;
  reserved_log log;
  /// The robot has every path its kinematics asks for (a holonomic one, and a car-like
  /// one for a car-like robot).
  bool has_path() const { return plan.status && (!plan.car || plan.car->status); }
};

struct scenario_plan {
  /// The robots planned, in order; shared so that a front end's objects can own them.
  std::vector<std::shared_ptr<planned_robot>> robots;
  /// For several robots that all have a path (and coordination not off).
  std::shared_ptr<coordination_plan> coordination;
  /// A field's run was cancelled or the observer asked to stop: nothing after it was
  /// done, and no run file was committed.
  bool cancelled = false;
  /// Robots without every path their kinematics asks for.
  int failures = 0;
};

/// /problem_*: the problem as numbers (docs/RUN_FILE.md), so a reader draws the workspace,
/// the obstacles and the robots without parsing /scenario.
void write_problem(run_file_writer& w, const planning::problem& pr);

/// Plans every robot of sc with `options` (memory guard first, then each robot; with
/// options.out the run file is written and committed unless cancelled), telling
/// `observer` as it goes. Errors come as wenn::error; no run file is left then.
scenario_plan plan_scenario(const planning::problem& pr, const plan_options& options,
                            plan_observer& observer);

} // namespace wenn::tools
