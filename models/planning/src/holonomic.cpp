#include "wenn/planning/holonomic.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wenn::planning {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;
// About 10 s of rasterising on this project's machines (3-4 us a draw, fill included);
// see docs/SCENARIO_FORMAT.md.
constexpr double max_c_obstacle_draws = 2e6;

double wrap_angle(double a) {
  a = std::fmod(a, two_pi);
  return a < 0 ? a + two_pi : a;
}

// Degrees to radians in [0, 2 pi), reduced in degrees first: fmod is exact, so a large
// angle keeps its value modulo 360 and never overflows on the way to radians.
double radians_of(double degrees) {
  return wrap_angle(std::fmod(degrees, 360.0) * std::numbers::pi / 180.0);
}

geometry::polygon to_polygon(const scenario::shape_spec& s) {
  geometry::polygon p;
  for (const auto& v : s.vertices) p.push_back({v.x, v.y});
  return p;
}

snapped_pose snap(const cspace& cs, const scenario::pose& p) {
  const auto& g = cs.grid;
  snapped_pose s;
  auto nearest = [](double v, double v0, double step, index_t n) {
    const auto i = static_cast<index_t>(std::llround((v - v0) / step));
    return std::clamp<index_t>(i, 0, n - 1);
  };
  const index_t i = nearest(p.x, g.x0, g.cell, g.nx);
  const index_t j = nearest(p.y, g.y0, g.cell, g.ny);
  s.x = g.x0 + static_cast<double>(i) * g.cell;
  s.y = g.y0 + static_cast<double>(j) * g.cell;
  s.coords = {i, j};
  const double theta = radians_of(p.theta_degrees);
  if (cs.three_d()) {
    index_t k =
        static_cast<index_t>(std::llround(wrap_angle(theta - g.theta0) / g.dtheta)) % g.ntheta;
    s.coords.push_back(k);
    s.theta = wrap_angle(g.theta0 + static_cast<double>(k) * g.dtheta);
  } else {
    s.theta = wrap_angle(g.theta0);
  }
  s.cell = cs.field_shape.linear(s.coords);
  s.moved = std::hypot(s.x - p.x, s.y - p.y);
  double turn = std::remainder(s.theta - theta, two_pi) * 180.0 / std::numbers::pi;
  s.turned_degrees = std::abs(turn) < 1e-9 ? 0.0 : turn;
  return s;
}

} // namespace

cspace build_cspace(const scenario::scenario& sc, std::size_t robot, geometry::cell_test test) {
  if (robot >= sc.robots.size()) throw logic_error("robot index out of range");
  const auto& st = sc.settings;
  cspace cs{};
  cs.neighbourhood = st.neighbourhood;
  cs.workspace = {sc.xmin, sc.xmax, sc.ymin, sc.ymax, {}};
  for (const auto& o : sc.obstacles) cs.workspace.obstacles.push_back(to_polygon(o));
  cs.robot = to_polygon(sc.robots[robot]);

  // Cells exist only inside the workspace and tile it (the parser checked that).
  auto& g = cs.grid;
  g.cell = st.resolution;
  g.nx = static_cast<index_t>(std::llround((sc.xmax - sc.xmin) / st.resolution));
  g.ny = static_cast<index_t>(std::llround((sc.ymax - sc.ymin) / st.resolution));
  g.x0 = sc.xmin + 0.5 * st.resolution;
  g.y0 = sc.ymin + 0.5 * st.resolution;
  g.ntheta = st.orientations;
  if (st.orientations == 1) {
    // A fixed orientation: the start's (section 5.1.2, case 2).
    g.theta0 = radians_of(sc.starts[robot].theta_degrees);
    g.dtheta = 0;
    cs.field_shape = shape({g.nx, g.ny});
  } else {
    // A periodic axis of 2 cells would make a neuron its own -1 and +1 neighbour.
    if (st.orientations < 3)
      throw input_error(sc.source + ": orientations " + std::to_string(st.orientations) +
                        ": expected 1 (a fixed orientation) or at least 3");
    g.theta0 = 0;
    g.dtheta = two_pi / static_cast<double>(st.orientations);
    cs.field_shape = shape({g.nx, g.ny, g.ntheta}, {false, false, true});
  }
  if (cs.neighbourhood > cs.field_shape.rank())
    throw input_error(sc.source + ": neighbourhood " + std::to_string(cs.neighbourhood) +
                      " needs a field of rank " + std::to_string(cs.neighbourhood) +
                      " or more, this one has " + std::to_string(cs.field_shape.rank()));

  // The parser has checked every shape with its own tolerance; Boost's validity may
  // still refuse one, and that is the user's data, not our bug: name the shape's line.
  auto require_valid = [&](const geometry::polygon& p, const scenario::shape_spec& spec,
                           const std::string& what) {
    if (const std::string problem = geometry::polygon_problem(p); !problem.empty())
      throw input_error(sc.source + ":" + std::to_string(spec.line) + ": expected " + what +
                        " to be a valid simple polygon, got " + problem);
  };
  require_valid(cs.robot, sc.robots[robot], "robot " + std::to_string(robot + 1));
  for (std::size_t o = 0; o < sc.obstacles.size(); ++o)
    require_valid(cs.workspace.obstacles[o], sc.obstacles[o], "obstacle " + std::to_string(o + 1));
  // A robot wider than the workspace at every orientation the grid has cannot be placed
  // anywhere: that is a mistake in the file (a unit, a sign), not a planning failure.
  {
    double best_x = INFINITY, best_y = INFINITY;
    bool fits = false;
    for (index_t k = 0; k < g.ntheta && !fits; ++k) {
      const auto placed =
          geometry::place(cs.robot, 0, 0, g.theta0 + static_cast<double>(k) * g.dtheta);
      double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
      for (const auto& v : placed) {
        lo_x = std::min(lo_x, v.x()), hi_x = std::max(hi_x, v.x());
        lo_y = std::min(lo_y, v.y()), hi_y = std::max(hi_y, v.y());
      }
      fits = hi_x - lo_x < sc.xmax - sc.xmin && hi_y - lo_y < sc.ymax - sc.ymin;
      if (hi_x - lo_x + hi_y - lo_y < best_x + best_y) best_x = hi_x - lo_x, best_y = hi_y - lo_y;
    }
    if (!fits) {
      char buf[256];
      std::snprintf(buf, sizeof buf,
                    "expected robot %zu to fit inside the workspace at one of its %lld "
                    "orientations, got at best %.6g x %.6g in a %.6g x %.6g workspace",
                    robot + 1, static_cast<long long>(g.ntheta), best_x, best_y, sc.xmax - sc.xmin,
                    sc.ymax - sc.ymin);
      throw input_error(sc.source + ":" + std::to_string(sc.robots[robot].line) + ": " + buf);
    }
  }
  // Rasterising draws one C-obstacle per robot piece, obstacle piece, layer and
  // sub-angle (and once more per layer for the centre test's count). Refuse, before
  // starting, what would take far longer than any plan should (minutes to hours).
  {
    const double robot_pieces = static_cast<double>(geometry::convex_pieces(cs.robot).size());
    double obstacle_pieces = 0;
    for (const auto& o : cs.workspace.obstacles)
      obstacle_pieces += static_cast<double>(geometry::convex_pieces(o).size());
    const auto cover = geometry::cover_of(cs.robot, g);
    const double draws =
        robot_pieces * obstacle_pieces * static_cast<double>(g.ntheta) * (cover.sub_angles + 1);
    if (draws > max_c_obstacle_draws) {
      char buf[320];
      std::snprintf(buf, sizeof buf,
                    "expected at most %.0e C-obstacles to draw (robot pieces x obstacle pieces x "
                    "orientations x (sub-angles + 1)), got %.0f x %.0f x %lld x %d = %.3g; use "
                    "fewer vertices or orientations",
                    max_c_obstacle_draws, robot_pieces, obstacle_pieces,
                    static_cast<long long>(g.ntheta), cover.sub_angles + 1, draws);
      throw input_error(sc.source + ":" + std::to_string(sc.robots[robot].line) + ": " + buf);
    }
  }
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

  cs.start = snap(cs, sc.starts[robot]);
  cs.goal = snap(cs, sc.goals[robot]);
  cs.start_free = cs.occupancy[static_cast<std::size_t>(cs.start.cell)] == 0;
  cs.goal_free = cs.occupancy[static_cast<std::size_t>(cs.goal.cell)] == 0;
  return cs;
}

std::vector<index_t> descend(const shape& s, std::span<const std::int32_t> activation,
                             index_t start, int k) {
  std::vector<index_t> path;
  if (activation[static_cast<std::size_t>(start)] <= 0) return path;
  const neighbourhood hood(s, std::min(std::max(k, 2), s.rank()));
  std::vector<index_t> c(static_cast<std::size_t>(s.rank()));
  index_t at = start;
  path.push_back(at);
  // The SAPF has no local minima (section 3.3): each step lowers the activation by at
  // least one, so this ends at the goal after at most activation[start] - 1 steps.
  while (activation[static_cast<std::size_t>(at)] > 1) {
    s.coords(at, c);
    index_t best = -1;
    std::int32_t best_x = activation[static_cast<std::size_t>(at)];
    for (int slot = 0; slot < hood.size(); ++slot) {
      const index_t j = hood.neighbour(s, c, slot);
      if (j < 0) continue;
      const std::int32_t xj = activation[static_cast<std::size_t>(j)];
      if (xj > 0 && xj < best_x) {
        best = j;
        best_x = xj;
      }
    }
    if (best < 0) throw logic_error("steepest descent found a local minimum");
    at = best;
    path.push_back(at);
  }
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
    rows.push_back(cs.three_d() ? wrap_angle(g.theta0 + static_cast<double>(c[2]) * g.dtheta)
                                : wrap_angle(g.theta0));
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
