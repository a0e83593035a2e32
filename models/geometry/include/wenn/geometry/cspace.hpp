#pragma once
// The rasterised C-space of section 4.6.1: a regular grid over (x, y, theta), one layer
// per orientation, and the protective layer of section 5.1.2.
//
// Soundness (docs/PLANNING.md): a cell is free only if the robot is free at every
// configuration of the cell's closed box (x and y within half a cell of the centre,
// theta within half an orientation step). The straight C-space motion between the
// centres of two free cells that are neighbours in the full neighbourhood (each
// coordinate differing by at most one cell, theta the shorter way round) spends its
// first half in the first box and its second half in the second, so it is free all the
// way.
#include "wenn/geometry/geometry.hpp"

#include <cstdint>
#include <vector>

namespace wenn::geometry {

/// A regular grid over (x, y, theta). Cell (i, j, k) is centred at
/// (x0 + i * cell, y0 + j * cell, theta0 + k * dtheta). With ntheta = 1 (dtheta 0) the
/// orientation is fixed at theta0 and a cell's box is a square.
struct cspace_grid {
  std::int64_t nx = 0, ny = 0, ntheta = 1;
  double x0 = 0, y0 = 0, cell = 1;
  double theta0 = 0, dtheta = 0;

  /// Half the size of a cell's box on x and y, and on theta (0 when ntheta is 1).
  double half_cell() const { return 0.5 * cell; }
  double half_turn() const { return ntheta > 1 ? 0.5 * dtheta : 0.0; }
  /// Index of cell (i, j, k) in an occupancy (C-order over [nx][ny][ntheta]).
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>((i * ny + j) * ntheta + k);
  }
};

/// How rasterise decides that a cell is blocked.
enum class cell_test {
  /// Blocked unless the robot is free at every configuration of the cell's closed box:
  /// sound, and conservative by a margin documented below. The planners' test.
  box,
  /// Blocked when the robot collides at the cell's centre: the thesis's test, which
  /// lets a path pass through walls thinner than a cell. Kept to show what soundness
  /// costs (`wenn plan`'s summary) and to prove the tests can catch it.
  centre,
};

/// How cell_test::box covers a layer's orientation interval [theta_k - d, theta_k + d]:
/// by the C-obstacles at `sub_angles` evenly spaced angles, each grown by `margin` (what
/// the robot's farthest vertex, at distance `reach`, sweeps in half a sub-step: the
/// chord 2 reach sin(step / 4)) on top of the half cell. Exact when ntheta is 1 (one
/// sub-angle, margin 0).
struct orientation_cover {
  int sub_angles = 1;
  double margin = 0;
};
orientation_cover cover_of(const polygon& robot_local, const cspace_grid& g);

/// Occupancy, C-order over [nx][ny][ntheta] (index (i * ny + j) * ntheta + k): 1 where
/// the cell is blocked by `test`, against the obstacles (through the C-obstacles of
/// their convex pieces and the robot's) and the border (the robot must lie strictly
/// inside the workspace).
///
/// cell_test::box is conservative, never optimistic: it blocks every cell some
/// configuration of whose box collides, and may block cells within `margin` (see
/// orientation_cover) plus a relative 1e-9 of one; the border is exact over the box.
/// cell_test::centre agrees cell by cell with exact_collision_checker at the centres,
/// theta0 + k * dtheta included (bit for bit at the border; at obstacles up to
/// rounding on points exactly on a C-obstacle's boundary).
/// Throws std::invalid_argument on a bad grid or polygon.
std::vector<std::uint8_t> rasterise(const workspace& ws, const polygon& robot_local,
                                    const cspace_grid& g, cell_test test = cell_test::box);

/// The protective layer of section 5.1.2 / 4.6.1: extra clearance on top of the cells'
/// soundness. Grows the blocked cells `layers` times over the full neighbourhood of x,
/// y (8) and, when ntheta > 1, theta (18, theta periodic). Neighbours off the x, y grid
/// are ignored. Stops early once a pass blocks nothing new. Throws
/// std::invalid_argument when the occupancy's size does not match the grid.
void add_protective_layer(std::vector<std::uint8_t>& occupancy, const cspace_grid& g, int layers);

} // namespace wenn::geometry
