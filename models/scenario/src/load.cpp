// A scenario's meaning (scenario.hpp, load): the syntax turned into one validated
// planning::problem. The parser has checked what the text alone says; here is what needs
// the exact geometry and the grid, each refusal naming the file and the line.
#include "wenn/engine/errors.hpp"
#include "wenn/geometry/cspace.hpp"
#include "wenn/planning/holonomic.hpp"
#include "wenn/scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wenn::scenario {
namespace {

// About 10 s of rasterising on this project's machines (3-4 us a draw, fill included);
// see docs/SCENARIO_FORMAT.md.
constexpr double max_c_obstacle_draws = 2e6;

geometry::polygon to_polygon(const shape_spec& s) {
  geometry::polygon p;
  for (const auto& v : s.vertices) p.push_back({v.x, v.y});
  return p;
}

// Radians of an angle reduced modulo 360 in degrees first: fmod is exact, so a large
// angle keeps its value modulo 360 and never overflows on the way to radians.
kinematics::pose to_pose(const pose& p) {
  return {Eigen::Vector2d(p.x, p.y), std::fmod(p.theta_degrees, 360.0) * std::numbers::pi / 180.0};
}

// Boost's validity may refuse a shape the parser's own tolerance let through; that is
// the user's data, not our bug: name the shape's line.
void require_valid(const planning::problem& pr, const geometry::polygon& p, int line,
                   const std::string& what) {
  if (const std::string problem = geometry::polygon_problem(p); !problem.empty())
    throw input_error(pr.at(line) + ": expected " + what + " to be a valid simple polygon, got " +
                      problem);
}

// A robot wider than the workspace at every orientation the grid has cannot be placed
// anywhere: that is a mistake in the file (a unit, a sign), not a planning failure.
void require_fit(const planning::problem& pr, std::size_t r, const geometry::cspace_grid& g) {
  const auto& ws = pr.workspace;
  double best_x = INFINITY, best_y = INFINITY;
  bool fits = false;
  for (index_t k = 0; k < g.ntheta && !fits; ++k) {
    const auto placed =
        geometry::place(pr.robots[r].shape, 0, 0, g.theta0 + static_cast<double>(k) * g.dtheta);
    double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
    for (const auto& v : placed) {
      lo_x = std::min(lo_x, v.x()), hi_x = std::max(hi_x, v.x());
      lo_y = std::min(lo_y, v.y()), hi_y = std::max(hi_y, v.y());
    }
    fits = hi_x - lo_x < ws.xmax - ws.xmin && hi_y - lo_y < ws.ymax - ws.ymin;
    if (hi_x - lo_x + hi_y - lo_y < best_x + best_y) best_x = hi_x - lo_x, best_y = hi_y - lo_y;
  }
  if (!fits) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "expected robot %zu to fit inside the workspace at one of its %lld "
                  "orientations, got at best %.6g x %.6g in a %.6g x %.6g workspace",
                  r + 1, static_cast<long long>(g.ntheta), best_x, best_y, ws.xmax - ws.xmin,
                  ws.ymax - ws.ymin);
    throw input_error(pr.at(pr.robots[r].line) + ": " + buf);
  }
}

// Rasterising draws one C-obstacle per robot piece, obstacle piece, layer and sub-angle
// (and once more per layer for the centre test's count). Refuse, before starting, what
// would take far longer than any plan should (minutes to hours).
void require_drawable(const planning::problem& pr, std::size_t r, const geometry::cspace_grid& g,
                      double obstacle_pieces) {
  const auto& robot = pr.robots[r].shape;
  const double robot_pieces = static_cast<double>(geometry::convex_pieces(robot).size());
  const auto cover = geometry::cover_of(robot, g);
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
    throw input_error(pr.at(pr.robots[r].line) + ": " + buf);
  }
}

} // namespace

planning::problem load(const scenario& sc) {
  planning::problem pr;
  pr.source = sc.source;
  pr.text = sc.text;
  pr.workspace = {sc.xmin, sc.xmax, sc.ymin, sc.ymax, {}};
  for (const auto& o : sc.obstacles) {
    pr.workspace.obstacles.push_back(to_polygon(o));
    pr.obstacle_lines.push_back(o.line);
    pr.obstacle_kinds.push_back(o.type);
  }
  for (std::size_t r = 0; r < sc.robots.size(); ++r)
    pr.robots.push_back({to_polygon(sc.robots[r]), to_pose(sc.starts[r]), to_pose(sc.goals[r]),
                         sc.robots[r].line, sc.robots[r].type});
  pr.settings = sc.settings;

  double obstacle_pieces = 0;
  for (std::size_t r = 0; r < pr.robots.size(); ++r) {
    require_valid(pr, pr.robots[r].shape, pr.robots[r].line, "robot " + std::to_string(r + 1));
    if (r == 0) {
      for (std::size_t o = 0; o < pr.workspace.obstacles.size(); ++o)
        require_valid(pr, pr.workspace.obstacles[o], pr.obstacle_lines[o],
                      "obstacle " + std::to_string(o + 1));
      for (const auto& o : pr.workspace.obstacles)
        obstacle_pieces += static_cast<double>(geometry::convex_pieces(o).size());
    }
    const geometry::cspace_grid g = planning::grid_of(pr, r);
    require_fit(pr, r, g);
    require_drawable(pr, r, g, obstacle_pieces);
  }
  return pr;
}

planning::problem read_problem(const std::filesystem::path& path) {
  return load(read(path));
}

} // namespace wenn::scenario
