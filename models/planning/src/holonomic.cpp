#include "wenn/planning/holonomic.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/kinematics/reeds_shepp.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace wenn::planning {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

snapped_pose snap(const cspace& cs, const kinematics::pose& p) {
  const auto& g = cs.grid;
  snapped_pose s;
  auto nearest = [](double v, double v0, double step, index_t n) {
    const auto i = static_cast<index_t>(std::llround((v - v0) / step));
    return std::clamp<index_t>(i, 0, n - 1);
  };
  const double px = p.position.x(), py = p.position.y();
  const index_t i = nearest(px, g.x0, g.cell, g.nx);
  const index_t j = nearest(py, g.y0, g.cell, g.ny);
  s.x = g.x0 + static_cast<double>(i) * g.cell;
  s.y = g.y0 + static_cast<double>(j) * g.cell;
  s.coords = {i, j};
  const double theta = kinematics::wrap_2pi(p.theta);
  if (cs.three_d()) {
    index_t k =
        static_cast<index_t>(std::llround(kinematics::wrap_2pi(theta - g.theta0) / g.dtheta)) %
        g.ntheta;
    s.coords.push_back(k);
    s.theta = kinematics::wrap_2pi(g.theta0 + static_cast<double>(k) * g.dtheta);
  } else {
    s.theta = kinematics::wrap_2pi(g.theta0);
  }
  s.cell = cs.field_shape.linear(s.coords);
  s.moved = std::hypot(s.x - px, s.y - py);
  double turn = std::remainder(s.theta - theta, two_pi) * 180.0 / std::numbers::pi;
  s.turned_degrees = std::abs(turn) < 1e-9 ? 0.0 : turn;
  return s;
}

} // namespace

geometry::cspace_grid grid_of(const problem& pr, std::size_t robot) {
  if (robot >= pr.robots.size()) throw logic_error("robot index out of range");
  const auto& st = pr.settings;
  const auto& ws = pr.workspace;
  // Cells exist only inside the workspace and tile it (the parser checked that).
  geometry::cspace_grid g;
  g.cell = st.resolution;
  g.nx = static_cast<index_t>(std::llround((ws.xmax - ws.xmin) / st.resolution));
  g.ny = static_cast<index_t>(std::llround((ws.ymax - ws.ymin) / st.resolution));
  g.x0 = ws.xmin + 0.5 * st.resolution;
  g.y0 = ws.ymin + 0.5 * st.resolution;
  g.ntheta = st.orientations;
  if (st.orientations == 1) {
    // A fixed orientation: the start's (section 5.1.2, case 2).
    g.theta0 = kinematics::wrap_2pi(pr.robots[robot].start.theta);
    g.dtheta = 0;
  } else {
    // The parser refuses 2: a periodic axis of 2 cells would make a neuron its own -1
    // and +1 neighbour.
    if (st.orientations < 3) throw logic_error("a periodic theta axis of fewer than 3 cells");
    g.theta0 = 0;
    g.dtheta = two_pi / static_cast<double>(st.orientations);
  }
  return g;
}

cspace build_cspace(const problem& pr, std::size_t robot, geometry::cell_test test) {
  cspace cs{};
  cs.grid = grid_of(pr, robot);
  const auto& st = pr.settings;
  const auto& g = cs.grid;
  cs.neighbourhood = st.neighbourhood;
  cs.workspace = pr.workspace;
  cs.robot = pr.robots[robot].shape;
  cs.field_shape =
      g.ntheta == 1 ? shape({g.nx, g.ny}) : shape({g.nx, g.ny, g.ntheta}, {false, false, true});
  // The parser refuses a K above the grid's rank, and load() every shape Boost would
  // refuse, a robot fitting nowhere and a C-space too dear to draw.
  if (cs.neighbourhood > cs.field_shape.rank())
    throw logic_error("neighbourhood above the C-space's rank");
  cs.occupancy = geometry::rasterise(cs.workspace, cs.robot, g, test);
  cs.cover = geometry::cover_of(cs.robot, g);
  if (test == geometry::cell_test::box) {
    // The box test blocks every cell the centre test does (a box holds its centre).
    const auto centre = geometry::rasterise(cs.workspace, cs.robot, g, geometry::cell_test::centre);
    for (std::size_t c = 0; c < centre.size(); ++c)
      cs.blocked_by_box_only += cs.occupancy[c] != 0 && centre[c] == 0;
  }
  cs.box_occupancy = cs.occupancy;
  geometry::add_protective_layer(cs.occupancy, g, st.protective_layer);

  cs.start = snap(cs, pr.robots[robot].start);
  cs.goal = snap(cs, pr.robots[robot].goal);
  cs.start_free = cs.occupancy[static_cast<std::size_t>(cs.start.cell)] == 0;
  cs.goal_free = cs.occupancy[static_cast<std::size_t>(cs.goal.cell)] == 0;
  return cs;
}

void descend_rows(const shape& s, index_t first, std::span<const std::int32_t> activation,
                  index_t lo, index_t hi, int k, std::vector<index_t>& path) {
  const auto x = [&](index_t i) {
    if (i < first || i - first >= static_cast<index_t>(activation.size()))
      throw logic_error("steepest descent: a cell outside the slab held");
    return activation[static_cast<std::size_t>(i - first)];
  };
  const neighbourhood hood(s, std::min(std::max(k, 2), s.rank()));
  std::vector<index_t> c(static_cast<std::size_t>(s.rank()));
  index_t at = path.back();
  // The SAPF has no local minima (section 3.3): each step lowers the activation by at
  // least one, so this ends at the goal after at most activation[start] - 1 steps.
  while (at >= lo && at < hi && x(at) > 1) {
    s.coords(at, c);
    index_t best = -1;
    std::int32_t best_x = x(at);
    for (int slot = 0; slot < hood.size(); ++slot) {
      const index_t j = hood.neighbour(s, c, slot);
      if (j < 0) continue;
      const std::int32_t xj = x(j);
      if (xj > 0 && xj < best_x) {
        best = j;
        best_x = xj;
      }
    }
    if (best < 0) throw logic_error("steepest descent found a local minimum");
    at = best;
    path.push_back(at);
  }
}

std::vector<index_t> descend(const shape& s, std::span<const std::int32_t> activation,
                             index_t start, int k) {
  std::vector<index_t> path;
  if (activation[static_cast<std::size_t>(start)] <= 0) return path;
  path.push_back(start);
  descend_rows(s, 0, activation, 0, s.size(), k, path);
  return path;
}

std::vector<double> to_world(const cspace& cs, std::span<const index_t> cells) {
  std::vector<double> rows;
  std::vector<index_t> c(static_cast<std::size_t>(cs.field_shape.rank()));
  const auto& g = cs.grid;
  for (const index_t i : cells) {
    cs.field_shape.coords(i, c);
    rows.push_back(g.x0 + static_cast<double>(c[0]) * g.cell);
    rows.push_back(g.y0 + static_cast<double>(c[1]) * g.cell);
    rows.push_back(cs.three_d()
                       ? kinematics::wrap_2pi(g.theta0 + static_cast<double>(c[2]) * g.dtheta)
                       : kinematics::wrap_2pi(g.theta0));
  }
  return rows;
}

double path_length(std::span<const double> rows) {
  double len = 0;
  for (std::size_t r = 3; r + 2 < rows.size(); r += 3)
    len += std::hypot(rows[r] - rows[r - 3], rows[r + 1] - rows[r - 2]);
  return len;
}

} // namespace wenn::planning
