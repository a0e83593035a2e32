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

/// The coordination diagram: the grid n_1 x ... x n_k and its obstacle cells.
struct diagram {
  shape grid = shape({1});
  int order = 1;                       ///< field_order(k): how many robots may advance in one step
  std::vector<std::uint8_t> occupancy; ///< 1 = some pair collides; C-order over grid
  /// For each pair (a, b), a < b, in order (0,1), (0,2), ..., (1,2), ...: n_a x n_b
  /// bytes, 1 where a at sample i and b at sample j collide (over their boxes).
  std::vector<std::vector<std::uint8_t>> pairs;
  std::vector<std::pair<int, int>> pair_robots;
};

/// The pair table of robots a and b: 1 where they collide with a anywhere in sample
/// i's box and b in sample j's box.
std::vector<std::uint8_t> pair_table(const robot_path& a, const robot_path& b, collision_test test);

/// Number of cells of the diagram of these paths (a double: it may not fit an index).
double diagram_cells(std::span<const robot_path> paths);

/// The whole diagram (pair tables, then every cell). Allocates diagram_cells bytes
/// and more: check memory first.
/// `order`: how many robots may advance in one step, 1 to field_order(k) (0: that, the
/// default; 1: one robot at a time, the thesis's sequences of section 5.3).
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
  std::vector<int> robots; ///< the robots involved in a failure, 0-based, ascending
  std::string why;         ///< one sentence, robots named 1-based as "robot_N"
  /// T x k sample indices, row t = every robot's sample at step t; starts at all 0,
  /// ends at all n_a - 1, each robot's index non-decreasing by at most 1 a step.
  std::vector<index_t> steps;
  int robots_count = 0;
  index_t length() const {
    return robots_count ? static_cast<index_t>(steps.size()) / robots_count : 0;
  }
};

/// The schedule from the equilibrium activations of the WENN field over the diagram
/// (goal neuron at the last index of every path, neighbourhood order d.order): from the
/// first index of every path, each step goes to the neighbour with the smallest non-zero
/// activation among those that advance at most d.order robots by one sample and leave
/// the others waiting, and from which the goal can still be reached so (ties: more robots
/// advancing, then the robots that advanced in the step before, then the lower offset). A robot
/// never moves back along its path (section 4.6.3's coordination is monotone); when only a schedule
/// that does exists, or none, the result says so and names the robots whose pair causes it.
schedule_result schedule(const diagram& d, std::span<const std::int32_t> activation);

/// The default sample spacing: a tenth of the smallest robot's smaller side (of its
/// bounding box in its own frame), small against every robot.
double default_spacing(std::span<const geometry::polygon> robots);

/// Name of robot r (0-based) in messages and the run file: "robot_<r+1>".
std::string robot_name(int r);

} // namespace wenn::coordination
