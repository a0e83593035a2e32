#pragma once
// Independent checks of the planners' soundness, by exact polygon tests only
// (exact_collision_checker: the placed robot against every obstacle and the border, in
// Boost.Geometry), never through C-obstacles or the raster:
// - every cell marked free is free over its whole closed box, sampled densely (corners,
//   edges and inside, on x, y and theta);
// - every motion between successive configurations of a path is free at many substeps
//   (straight in x and y, theta the shorter way round).
#include "wenn/geometry/cspace.hpp"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace wenn::testing {

struct violations {
  std::int64_t count = 0;
  std::string first; ///< where the first one is, for the failure message
};

/// Samples each free cell's box at `per_axis` evenly spaced values per axis from one
/// side to the other (both included: the corners and edges are sampled), theta too
/// when the grid has orientation layers.
inline violations free_cells_collide(const geometry::workspace& ws, const geometry::polygon& robot,
                                     const geometry::cspace_grid& g,
                                     const std::vector<std::uint8_t>& occ, int per_axis = 5) {
  const geometry::exact_collision_checker exact(ws, robot);
  const double h = g.half_cell(), d = g.half_turn();
  const int nt_samples = g.ntheta > 1 ? per_axis : 1;
  auto at = [&](int s, int n) { return n == 1 ? 0.0 : -1.0 + 2.0 * s / (n - 1); };
  violations v;
  for (std::int64_t i = 0; i < g.nx; ++i)
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t k = 0; k < g.ntheta; ++k) {
        if (occ[static_cast<std::size_t>((i * g.ny + j) * g.ntheta + k)] != 0) continue;
        const double xc = g.x0 + static_cast<double>(i) * g.cell;
        const double yc = g.y0 + static_cast<double>(j) * g.cell;
        const double tc = g.theta0 + static_cast<double>(k) * g.dtheta;
        bool bad = false;
        for (int a = 0; a < per_axis && !bad; ++a)
          for (int b = 0; b < per_axis && !bad; ++b)
            for (int c = 0; c < nt_samples && !bad; ++c) {
              const double x = xc + at(a, per_axis) * h, y = yc + at(b, per_axis) * h,
                           t = tc + at(c, nt_samples) * d;
              if (!exact.in_collision(x, y, t)) continue;
              bad = true;
              if (v.count == 0) {
                std::ostringstream s;
                s.precision(10);
                s << "cell (" << i << ", " << j << ", " << k << ") is free but the robot at (" << x
                  << ", " << y << ", " << t * 180 / std::numbers::pi << " deg) collides";
                v.first = s.str();
              }
            }
        v.count += bad;
      }
  return v;
}

/// Checks each motion between successive rows (x, y, theta) at `substeps` points
/// (ends included): straight in x and y, theta the shorter way round.
inline violations path_motion_collides(const geometry::workspace& ws,
                                       const geometry::polygon& robot,
                                       const std::vector<double>& rows, int substeps = 24) {
  const geometry::exact_collision_checker exact(ws, robot);
  violations v;
  for (std::size_t r = 3; r + 2 < rows.size(); r += 3) {
    const double x0 = rows[r - 3], y0 = rows[r - 2], t0 = rows[r - 1];
    const double dx = rows[r] - x0, dy = rows[r + 1] - y0;
    const double dt = std::remainder(rows[r + 2] - t0, 2 * std::numbers::pi);
    for (int s = 0; s <= substeps; ++s) {
      const double f = static_cast<double>(s) / substeps;
      if (!exact.in_collision(x0 + f * dx, y0 + f * dy, t0 + f * dt)) continue;
      if (v.count == 0) {
        std::ostringstream m;
        m.precision(10);
        m << "step " << r / 3 << " collides at " << f << " of the way, (" << x0 + f * dx << ", "
          << y0 + f * dy << ", " << (t0 + f * dt) * 180 / std::numbers::pi << " deg)";
        v.first = m.str();
      }
      ++v.count;
      break;
    }
  }
  return v;
}

} // namespace wenn::testing
