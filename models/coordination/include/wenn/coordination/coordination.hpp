#pragma once
// Path coordination (sections 4.5 and 4.6.3): each robot's path is planned alone; the
// coordination space has one axis per robot, the sample index along its path; a cell is
// an obstacle where two robots would collide at those positions; a schedule is a path
// through the free cells from the first index of every path to the last. The space is
// a WENN field like any other (the caller runs it); this room knows paths, robots and
// the diagram, and nothing of the command line.
//
// Soundness (docs/PLANNING.md, "Coordination"): a cell c is free only if every pair of
// robots is apart while each robot a is anywhere within half a sample of c_a along its
// path (its "box"), not only at the samples. A schedule step from c to a neighbour c'
// moves every robot a from sample c_a to c'_a at a uniform rate along its own path, so
// in the first half of the step every robot is in c's box and in the second half in
// c''s: if both cells are free, the robots stay apart for the whole step. Each path is
// free of the obstacles all the way by its own planner (holonomic cells, certified
// Reeds-Shepp curves); the schedule only re-times it.
#include "wenn/engine/shape.hpp"
#include "wenn/geometry/geometry.hpp"
#include "wenn/kinematics/reeds_shepp.hpp"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wenn::coordination {

/// A robot's path resampled for the coordination space: poses at samples 0 .. n-1, and
/// the exact motion between them (the pose at any real parameter t in [0, n-1]).
class robot_path {
public:
  /// A car-like path: successive Reeds-Shepp curves, each cut into equal arc-length
  /// steps of at most `spacing`; the last sample is `goal` exactly. `robot` is the polygon in
  /// its own frame (for its reach).
  static robot_path from_curves(std::vector<kinematics::curve> pieces, const kinematics::pose& goal,
                                const geometry::polygon& robot, double spacing);
  /// A holonomic path: K x 3 rows (x, y, theta in radians), straight in x and y and in
  /// theta the shorter way round between rows; each row-to-row motion is cut into equal
  /// sub-steps in which no point of the robot travels more than `spacing`.
  static robot_path from_rows(std::span<const double> rows, const geometry::polygon& robot,
                              double spacing);
  /// How many samples from_curves and from_rows would make, counted without making them
  /// (a double: it may not fit an index), so that a spacing too fine for memory is
  /// refused before the samples are allocated.
  static double count_curves(std::vector<kinematics::curve> pieces, const geometry::polygon& robot,
                             double spacing);
  static double count_rows(std::span<const double> rows, const geometry::polygon& robot,
                           double spacing);

  index_t size() const { return static_cast<index_t>(samples_.size()); }
  const kinematics::pose& sample(index_t i) const { return samples_[static_cast<std::size_t>(i)]; }
  /// The exact pose at parameter t (clamped to [0, size()-1]); at(i) = sample(i).
  kinematics::pose at(double t) const;
  /// Upper bounds, between two successive samples, on how far the reference point
  /// travels (`reference_step`) and how far any point of the robot travels
  /// (`point_step`).
  double reference_step() const { return reference_step_; }
  double point_step() const { return point_step_; }
  /// Length of travel of the reference point, world units.
  double length() const { return length_; }
  const geometry::polygon& robot() const { return robot_; }

private:
  // One leg of the path: a Reeds-Shepp curve or a straight holonomic motion, cut into
  // `steps` equal sub-steps, its samples first .. first + steps.
  struct leg {
    kinematics::curve curve;
    kinematics::pose from, to;
    bool straight = false;
    index_t first = 0, steps = 1;
  };
  void add_leg(leg l, double reference_length, double point_length, double spacing);
  kinematics::pose leg_at(const leg& l, double u) const;
  static robot_path curves_path(std::vector<kinematics::curve> pieces, const kinematics::pose& goal,
                                const geometry::polygon& robot, double spacing, bool count_only);
  static robot_path rows_path(std::span<const double> rows, const geometry::polygon& robot,
                              double spacing, bool count_only);

  bool count_only_ = false; // add_leg counts samples into counted_ and makes none
  double counted_ = 0;

  std::vector<leg> legs_;
  std::vector<kinematics::pose> samples_;
  geometry::polygon robot_;
  double reference_step_ = 0, point_step_ = 0, length_ = 0;
};

/// How two robots are tested for collision over their boxes.
enum class collision_test {
  circles, ///< bounding circles about the reference points, as in section 4.6.3
  polygons ///< exact polygon distance (Boost.Geometry), less conservative
};

/// The neighbourhood order of the coordination field of k robots: k (the full
/// neighbourhood, any robots advancing at once) while its 3^k - 1 neighbours fit the
/// engine's max_neighbours (k <= 6), else the largest order that fits (3 for 7 robots:
/// at most three advance in one step).
int field_order(int robots);

/// One axis of the coordination space: its robot's samples 0 .. n-1 cut into cells of
/// consecutive samples, cell c holding samples first[c] .. first[c + 1] - 1 (first
/// starts at 0 and ends at n). A cell's box is the union of its samples' boxes: the
/// path from half a sample before its first sample to half a sample after its last.
struct axis_cells {
  std::vector<index_t> first;
  index_t cells() const { return static_cast<index_t>(first.size()) - 1; }
  index_t last_sample(index_t cell) const { return first[static_cast<std::size_t>(cell) + 1] - 1; }
  /// One cell a sample: today's uniform axis.
  static axis_cells fine(index_t samples);
};

/// How the coordination space's axes are cut (docs/PLANNING.md, "Resolution").
enum class axes_kind {
  fine,     ///< one cell a sample along the whole path
  conflicts ///< one cell for each stretch where the robot meets no one of its group; in
            ///< the stretches where it can meet one, cells of `chunk` samples
};

/// The coordination diagram: the grid of cells c_1 x ... x c_k and its obstacle cells.
struct diagram {
  shape grid = shape({1});
  int order = 1;                       ///< field_order(k): how many robots may advance in one step
  std::vector<std::uint8_t> occupancy; ///< 1 = some pair collides; C-order over grid
  /// For each pair (a, b), a < b, in order (0,1), (0,2), ..., (1,2), ...: c_a x c_b
  /// bytes, 1 where a anywhere in cell i's box and b in cell j's box collide.
  std::vector<std::vector<std::uint8_t>> pairs;
  std::vector<std::pair<int, int>> pair_robots;
  std::vector<axis_cells> axes; ///< per robot, its samples' cells
  /// The robots' numbers in messages (robot_name), when the diagram is a group's of a
  /// larger scenario; empty: 0 .. k-1.
  std::vector<int> names;
};

/// The pair table of robots a and b: 1 where they collide with a anywhere in sample
/// i's box and b in sample j's box.
std::vector<std::uint8_t> pair_table(const robot_path& a, const robot_path& b, collision_test test);

/// Whether robots a and b can ever meet: whether the exact polygon test blocks any
/// pair of their samples' boxes (pair_table(a, b, polygons) has a 1). Robots that
/// cannot may move at any times at all without touching.
bool can_meet(const robot_path& a, const robot_path& b);

/// The robots coupled by can_meet, directly or through others: the connected
/// components, each ascending, in the order of their first robot; a robot that meets no
/// one is a group of its own.
std::vector<std::vector<int>> coupled_groups(std::span<const robot_path> paths);

/// Number of cells of the fine diagram of these paths (a double: it may not fit an index).
double diagram_cells(std::span<const robot_path> paths);

/// The coordination space of some paths before a cell of it is made: its axes and the
/// pair tables over their cells, small next to the space itself.
struct diagram_plan {
  std::vector<axis_cells> axes;
  std::vector<std::vector<std::uint8_t>> pairs; ///< as diagram::pairs
  std::vector<std::pair<int, int>> pair_robots;
  /// Per robot, the most samples one cell of a conflict stretch holds (1: as fine as
  /// the samples there).
  std::vector<index_t> chunk;
  double fine_cells = 0; ///< the product of the samples a path
  double cells = 0;      ///< the product of the cells an axis
};

/// The axes and pair tables of the paths' coordination space. `conflicts`: free stretches
/// of one cell each, and, while the cells number more than `cell_budget` (0: no budget),
/// the robot with the most cells has its conflict stretches' cells doubled in length;
/// when even a cell a stretch is too many, plan.cells says so (the caller refuses).
diagram_plan plan_diagram(std::span<const robot_path> paths, collision_test test, axes_kind kind,
                          double cell_budget = 0);

/// The whole diagram of a plan (every cell). Allocates plan.cells bytes and more: check
/// memory first.
/// `order`: how many robots may advance in one step, 1 to field_order(k) (0: that, the
/// default; 1: one robot at a time, the thesis's sequences of section 5.3).
diagram build_diagram(diagram_plan plan, int order = 0);
/// The diagram of a plan without its occupancy (grid, order, pairs, axes): for slabs
/// that make their own rows of it (diagram_rows).
diagram diagram_frame(diagram_plan plan, int order = 0);
/// Rows [first_row, end_row) of axis 0 of the diagram's occupancy (C order, each row the
/// other axes' cells), as build_diagram makes them.
std::vector<std::uint8_t> diagram_rows(const diagram& frame, index_t first_row, index_t end_row);
/// The fine diagram (one cell a sample) of the paths.
diagram build_diagram(std::span<const robot_path> paths, collision_test test, int order = 0);

enum class outcome {
  found,
  start_collides, ///< two robots overlap at their starts
  goal_collides,  ///< two robots overlap at their goals
  blocked,        ///< no free route at all: the paths block each other for good
  must_back_up,   ///< only a schedule that moves a robot back along its path exists
};

struct schedule_result {
  enum outcome status = outcome::found;
  std::vector<int>
      robots;      ///< the robots involved in a failure, 0-based (as diagram::names), ascending
  std::string why; ///< one sentence, robots named 1-based as "robot_N"
  /// T x k sample indices, row t = every robot's sample at step t; starts at all 0,
  /// ends at all n_a - 1, each robot's index changing by at most 1 a step, and never
  /// decreasing unless the schedule backs up.
  std::vector<index_t> steps;
  int robots_count = 0;
  /// Robot-steps back along a path (only when schedule() was allowed to back up).
  index_t backs = 0;
  index_t length() const {
    return robots_count ? static_cast<index_t>(steps.size()) / robots_count : 0;
  }
};

/// The schedule over the diagram's cells from the equilibrium activations of the WENN
/// field over it (goal neuron at the last cell of every axis, neighbourhood order
/// d.order): from the first cell of every axis, each step goes to the neighbour with the
/// smallest non-zero activation among those that advance at most d.order robots by one
/// cell and leave the others waiting, and from which the goal can still be reached so
/// (ties: the robots soonest at their cells' ends as to_samples moves them, then more
/// robots advancing, then the robots that advanced in the step before, then the higher
/// offset). Without `back_up` a robot never moves back along its path (section 4.6.3's
/// coordination is monotone); when only a schedule that does exists, or none, the result
/// says so and names the robots whose pair causes it. With `back_up`, where no schedule
/// with every robot moving forward exists but the start reaches the goal over the
/// field's neighbourhood, the schedule follows the field's gradient instead, some robots
/// moving back along their paths (sound by the same boxes: a box is the same whichever
/// way the robot goes through it); `backs` counts those steps.
schedule_result schedule(const diagram& d, std::span<const std::int32_t> activation,
                         bool back_up = false);

/// The schedule of schedule() in steps over rows of the diagram (axis 0), for a diagram
/// whose cells are held in slabs, one a process (tools' MPI path): schedule() is these
/// steps over one slab of every row. A slab's cells are one contiguous range of the C
/// order, whole rows of axis 0, with the row on either side of them that a step reaches
/// (a halo row) where there is one; every step here looks at most one row along axis 0.
/// `d` is the diagram without its occupancy where the slabs hold it (grid, order,
/// pairs, pair_robots, axes, names).
struct schedule_rows {
  index_t first = 0; ///< the first cell held (of the low halo row where there is one)
  index_t lo = 0;    ///< the first cell owned (whole rows: a multiple of the row size)
  index_t hi = 0;    ///< one past the last owned
  std::span<const std::uint8_t> occupancy;  ///< the cells held: [first, first + size)
  std::span<const std::int32_t> activation; ///< the same cells' equilibrium activations
};

/// schedule()'s failures at the ends: start_collides when the first cell is blocked,
/// goal_collides when the last is, blocked when the start's activation is not positive
/// (no route at all); nothing when none of them holds.
std::optional<schedule_result> failure_at_ends(const diagram& d, bool start_blocked,
                                               bool goal_blocked, std::int32_t start_activation);
/// must_back_up's failure, naming the pairs behind it.
schedule_result must_back_up(const diagram& d);

/// The cells reachable from the start by monotone moves, over a slab's owned cells, in
/// ascending order: `from` spans the cells held, its low halo row set already (the slab
/// below's last owned row), and its owned cells are set here.
void reach_from(const diagram& d, const schedule_rows& s, std::span<std::uint8_t> from);
/// The cells that are reachable so and reach the goal so (schedule()'s live cells), over
/// the owned cells in descending order: `to` spans the cells held, its high halo row set
/// already (the slab above's first owned row).
void reach_to(const diagram& d, const schedule_rows& s, std::span<const std::uint8_t> from,
              std::span<std::uint8_t> to);

/// The descent's state between slabs: where it is, and the schedule so far.
struct descent {
  index_t cell = 0;            ///< the cell it stands on
  std::vector<index_t> coords; ///< its coordinates
  std::vector<index_t> pos;    ///< every robot's sample as to_samples moves it
  std::uint32_t last = 0;      ///< the robots of the last step
  schedule_result result;      ///< the steps so far, every robot at 0 first
};
/// The descent at the start cell.
descent start_descent(const diagram& d);
/// Descends (monotone, schedule()'s ties) while the cell is owned and not the goal; `to`
/// as reach_to left it, its high halo row included. Ends on the goal or on the first cell
/// past the owned ones.
void descend(const diagram& d, const schedule_rows& s, std::span<const std::uint8_t> to,
             descent& st);
/// The field's gradient, some robots moving back (schedule() with back_up where to[start]
/// is 0), while the cell is owned and not the goal. Ends on the goal or on the first cell
/// outside the owned ones, below or above.
void descend_backing_up(const diagram& d, const schedule_rows& s, descent& st);

/// A schedule over a diagram's cells as one over the paths' samples (the same when every
/// cell is one sample). Each step of `over_cells` from cell c to c' becomes: the robots
/// that change cell advance to their cells' last samples, then all of them cross into
/// their next cells' first samples in one step together; meanwhile every robot advances
/// within its own cell at every step (in a cell it is apart from the others wherever in
/// it it is). Each step moves a robot at most one sample, and at every moment every
/// robot is within the box of its cell of c or, crossing, of c', both free: the
/// schedule in samples is as sound as the one over cells.
schedule_result to_samples(const diagram& d, const schedule_result& over_cells);

/// Groups' schedules (over samples) run side by side: `groups` the robots of each
/// (as coupled_groups), `schedules` one per group, `samples` each robot's path length;
/// every group starts at step 0 and waits at its goals once there; a group of one robot
/// may have an empty schedule (robots_count 0): it drives straight through its samples.
/// Sound when robots of different groups never meet (can_meet).
schedule_result side_by_side(const std::vector<std::vector<int>>& groups,
                             const std::vector<schedule_result>& schedules,
                             std::span<const index_t> samples);

/// The default sample spacing: a tenth of the smallest robot's smaller side (of its
/// bounding box in its own frame), small against every robot.
double default_spacing(std::span<const geometry::polygon> robots);

/// Name of robot r (0-based) in messages and the run file: "robot_<r+1>".
std::string robot_name(int r);

} // namespace wenn::coordination
