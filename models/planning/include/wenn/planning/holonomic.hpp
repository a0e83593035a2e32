#pragma once
// The holonomic planner of sections 4.6.1 and 5.1: a planning problem's C-space, rasterised
// at its resolution (one layer per orientation, theta periodic), mapped onto a SAPF
// WENN (C-obstacles inhibited, the goal excited), and the path of steepest descent
// over the equilibrium activations from the start's cell to the goal's.
#include "wenn/engine/stepper.hpp"
#include "wenn/geometry/cspace.hpp"
#include "wenn/planning/problem.hpp"

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace wenn::planning {

/// A configuration snapped to its grid cell.
struct snapped_pose {
  std::vector<index_t> coords;    ///< grid coordinates (x, y[, theta])
  index_t cell = 0;               ///< C-order linear index
  double x = 0, y = 0, theta = 0; ///< the cell centre (theta in radians)
  double moved = 0;               ///< distance in world units from the pose as given
  double turned_degrees = 0;      ///< |theta change|, degrees, in (-180, 180]
};

/// The discretised C-space of one robot of a scenario.
struct cspace {
  geometry::cspace_grid grid;
  shape field_shape = shape({1});      ///< [nx, ny] or [nx, ny, ntheta], theta periodic
  std::vector<std::uint8_t> occupancy; ///< 1 = C-obstacle (protective layer included)
  /// The box test alone, before the protective layer: sound too (PLANNING.md). The
  /// car-like converter certifies its curves on it, the layer being the room they need.
  std::vector<std::uint8_t> box_occupancy;
  /// Cells the thesis's centre test alone would have left free that the box test
  /// blocks, before the protective layer: what soundness costs.
  index_t blocked_by_box_only = 0;
  geometry::orientation_cover cover; ///< how the box test covered each orientation step
  geometry::workspace workspace;
  geometry::polygon robot; ///< in the robot's own frame
  snapped_pose start, goal;
  bool start_free = false, goal_free = false;
  int neighbourhood = 2; ///< K of the field

  bool three_d() const { return field_shape.rank() == 3; }
};

/// Robot `robot`'s C-space grid under the problem's settings: cells tiling the workspace,
/// and one orientation (the start's) or `orientations` steps over 2 pi.
geometry::cspace_grid grid_of(const problem& pr, std::size_t robot);

/// Builds robot `robot`'s C-space: the workspace's obstacles and border, the robot's
/// polygon, the grid of grid_of, cells blocked by `test` (the sound box test unless a
/// test asks for the thesis's centre test), the protective layer; snaps start and goal.
/// The problem is valid as scenario::load made it: nothing here is the user's mistake.
cspace build_cspace(const problem& pr, std::size_t robot,
                    geometry::cell_test test = geometry::cell_test::box);

/// The path of steepest descent (section 3.3, Figure 3.4) from `start` over an
/// equilibrium field: successive cells are neighbours in the full neighbourhood, so with
/// box-tested cells the straight motion between them is free (cspace.hpp). Each step goes to the
/// neighbour with the smallest non-zero activation (the first in slot order on a tie) until the
/// activation-1 goal. Uses the neighbourhood of order max(k, 2) (capped at the rank): the full
/// neighbourhood of section 4.6.1, 8 neighbours in 2-D and 18 in 3-D. Empty when start is inactive.
std::vector<index_t> descend(const shape& s, std::span<const std::int32_t> activation,
                             index_t start, int k);

/// descend()'s steps over a slab of rows of the field (axis 0), for a field held in slabs
/// by several processes: from path.back() while it lies in the owned cells [lo, hi) and
/// its activation is above 1 (the goal's), each step appended to `path`. `activation`
/// holds the cells [first, first + size): the owned ones and the rows either side that a
/// step reaches. Ends on the goal or on the first cell past the owned ones; descend() is
/// this over one slab of every cell.
void descend_rows(const shape& s, index_t first, std::span<const std::int32_t> activation,
                  index_t lo, index_t hi, int k, std::vector<index_t>& path);

/// The motion between successive rows of a holonomic path that the box-tested cells
/// guarantee free; written to the run file beside the path.
inline constexpr std::string_view holonomic_motion =
    "straight in x and y and in theta the shorter way round, between successive rows; "
    "free all the way: each row is the centre of a cell the robot is free over whole";

/// World configurations of path cells, K x 3 rows of x, y, theta (radians, [0, 2 pi)).
std::vector<double> to_world(const cspace& cs, std::span<const index_t> cells);

/// Path length in world units: the sum of the x-y distances between successive rows.
double path_length(std::span<const double> rows);

} // namespace wenn::planning
