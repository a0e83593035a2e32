// The holonomic planner on random scenarios: every cell left free is free over its whole
// box and every motion between path configurations is free at many substeps, both by
// exact polygon tests; successive configurations are grid neighbours, activation falls
// by one a step to the goal's cell, and both steppers give the same field and path.
// With the thesis's centre test switched back on, the same checks fail. Straight
// corridors stay passable.
#include "wenn/planning/holonomic.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/scenario/scenario.hpp"

#include "../soundness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <sstream>

using namespace wenn;

namespace {

struct planned {
  std::vector<std::int32_t> activation;
  std::vector<sapf::weight> weights;
  std::vector<index_t> path;
};

planned plan(const planning::cspace& cs, stepper_mode mode, int threads) {
  sapf::sapf_field f(cs.field_shape, cs.neighbourhood);
  sapf::map_cspace(f, cs.occupancy, cs.goal.cell);
  const execution_context ctx(threads);
  run_options opt;
  opt.mode = mode;
  run(f, ctx, opt);
  planned p;
  p.activation.assign(f.activation().begin(), f.activation().end());
  p.weights.assign(f.weight_bytes().begin(), f.weight_bytes().end());
  if (cs.start_free && cs.goal_free)
    p.path = planning::descend(cs.field_shape, f.activation(), cs.start.cell, cs.neighbourhood);
  return p;
}

// Grid neighbours in the descent's neighbourhood: x, y differ by at most one, theta by
// at most one modulo ntheta, and at most max_changed coordinates change (2: 8 in 2-D
// and 18 in 3-D; 3: 26).
bool grid_neighbours(const shape& s, index_t a, index_t b, int max_changed) {
  std::vector<index_t> ca(static_cast<std::size_t>(s.rank())), cb(ca.size());
  s.coords(a, ca);
  s.coords(b, cb);
  int changed = 0;
  for (int ax = 0; ax < s.rank(); ++ax) {
    index_t d = std::abs(ca[static_cast<std::size_t>(ax)] - cb[static_cast<std::size_t>(ax)]);
    if (s.periodic(ax)) d = std::min(d, s.dim(ax) - d);
    if (d > 1) return false;
    changed += d == 1;
  }
  return changed >= 1 && changed <= max_changed;
}

void check_path(const planning::cspace& cs, const planned& p) {
  ASSERT_FALSE(p.path.empty());
  // Each step lowers the activation by exactly one when the descent's neighbourhood is
  // the field's (K >= 2, or the 26 of K = 3), so the path is a shortest one; a K = 1
  // field descended over the full neighbourhood may drop faster.
  const auto start_x = p.activation[static_cast<std::size_t>(cs.start.cell)];
  if (cs.neighbourhood >= 2)
    EXPECT_EQ(static_cast<std::int64_t>(p.path.size()) - 1, start_x - 1);
  else
    EXPECT_LE(static_cast<std::int64_t>(p.path.size()) - 1, start_x - 1);
  EXPECT_EQ(p.path.front(), cs.start.cell);
  EXPECT_EQ(p.path.back(), cs.goal.cell);
  EXPECT_EQ(p.activation[static_cast<std::size_t>(cs.goal.cell)], 1);
  const geometry::exact_collision_checker exact(cs.workspace, cs.robot);
  const auto rows = planning::to_world(cs, p.path);
  for (std::size_t k = 0; k < p.path.size(); ++k) {
    EXPECT_FALSE(exact.in_collision(rows[3 * k], rows[3 * k + 1], rows[3 * k + 2]))
        << "configuration " << k << " (" << rows[3 * k] << ", " << rows[3 * k + 1] << ", "
        << rows[3 * k + 2] << ") collides";
    if (k > 0) {
      EXPECT_TRUE(
          grid_neighbours(cs.field_shape, p.path[k - 1], p.path[k], std::max(cs.neighbourhood, 2)))
          << "step " << k;
      EXPECT_LT(p.activation[static_cast<std::size_t>(p.path[k])],
                p.activation[static_cast<std::size_t>(p.path[k - 1])])
          << "step " << k;
    }
  }
  const auto motion = wenn::testing::path_motion_collides(cs.workspace, cs.robot, rows, 24);
  EXPECT_EQ(motion.count, 0) << motion.first;
}

std::string random_scenario(std::mt19937_64& rng, int orientations) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "Workspace:\n0 20\n0 16\nObstacles:\n";
  const int n = 2 + static_cast<int>(u(rng) * 4);
  s << n << "\n";
  for (int i = 0; i < n; ++i) {
    // A random convex polygon: points on an ellipse at sorted random angles.
    const double cx = 2 + 16 * u(rng), cy = 2 + 12 * u(rng), rx = 0.5 + 2.5 * u(rng),
                 ry = 0.5 + 2.5 * u(rng);
    std::vector<double> ang;
    const int m = 3 + static_cast<int>(u(rng) * 5);
    for (int k = 0; k < m; ++k) ang.push_back(2 * std::numbers::pi * u(rng));
    std::sort(ang.begin(), ang.end());
    ang.erase(std::unique(ang.begin(), ang.end(), [](double a, double b) { return b - a < 0.2; }),
              ang.end());
    while (ang.size() < 3) ang = {0.1, 2.2, 4.3};
    s << "Polygon " << ang.size() << "\n";
    for (double a : ang) s << cx + rx * std::cos(a) << " " << cy + ry * std::sin(a) << "\n";
  }
  const double hl = 0.3 + 0.7 * u(rng), hw = 0.2 + 0.3 * u(rng);
  s << "Robot:\n1\nRectangle\n"
    << hl << " " << -hw << "\n"
    << hl << " " << hw << "\n"
    << -hl << " " << hw << "\n"
    << -hl << " " << -hw << "\n";
  // With one fixed orientation the goal's theta must be the start's.
  const double start_theta = 360 * u(rng), goal_theta = 360 * u(rng);
  s << "Start:\n" << 0.5 + 19 * u(rng) << " " << 0.5 + 15 * u(rng) << " " << start_theta << "\n";
  s << "Goal:\n"
    << 0.5 + 19 * u(rng) << " " << 0.5 + 15 * u(rng) << " "
    << (orientations == 1 ? start_theta : goal_theta) << "\n";
  s << "Settings:\nresolution 0.5\norientations " << orientations
    << "\nneighbourhood 2\nprotective_layer " << static_cast<int>(u(rng) * 2) << "\n";
  return s.str();
}

} // namespace

TEST(holonomic, random_scenarios_give_free_descending_neighbour_paths) {
  std::mt19937_64 rng(2026);
  int found = 0;
  for (int t = 0; t < 36; ++t) {
    const int orientations = t % 3 == 0 ? 1 : (t % 3 == 1 ? 8 : 12);
    const std::string text = random_scenario(rng, orientations);
    SCOPED_TRACE(text);
    const auto sc = scenario::parse(text, "random.ws");
    const auto cs = planning::build_cspace(scenario::load(sc), 0);
    const planned sweep = plan(cs, stepper_mode::sweep, 2);
    const planned event = plan(cs, stepper_mode::event, 1);
    ASSERT_EQ(sweep.activation, event.activation);
    ASSERT_EQ(sweep.weights, event.weights);
    ASSERT_EQ(sweep.path, event.path);
    const bool reachable = cs.start_free && cs.goal_free &&
                           sweep.activation[static_cast<std::size_t>(cs.start.cell)] > 0;
    if (!reachable) {
      EXPECT_TRUE(sweep.path.empty() || !cs.start_free || !cs.goal_free);
      continue;
    }
    ++found;
    check_path(cs, sweep);
  }
  // The random family must exercise real paths, not only failures.
  EXPECT_GE(found, 12);
}

TEST(holonomic, descend_on_a_hand_field) {
  // 1-D corridor as a 2-D strip: activations 3 2 1 from left to right.
  const shape s({3, 1});
  const std::vector<std::int32_t> x = {3, 2, 1};
  EXPECT_EQ(planning::descend(s, x, 0, 1), (std::vector<index_t>{0, 1, 2}));
  const std::vector<std::int32_t> dead = {0, 2, 1};
  EXPECT_TRUE(planning::descend(s, dead, 0, 1).empty());
}

TEST(holonomic, snapping_reports_the_move) {
  const auto sc = scenario::parse(
      "Workspace:\n0 10\n0 10\nObstacles:\n0\nRobot:\n1\nRectangle\n0.2 -0.1\n0.2 0.1\n"
      "-0.2 0.1\n-0.2 -0.1\nStart:\n1.1 1.3 47\nGoal:\n8.75 8.25 352\nSettings:\n"
      "resolution 0.5\norientations 18\n",
      "snap.ws");
  const auto cs = planning::build_cspace(scenario::load(sc), 0);
  EXPECT_EQ(cs.start.coords, (std::vector<index_t>{2, 2, 2})); // 47 deg -> 40 deg
  EXPECT_NEAR(cs.start.x, 1.25, 1e-12);
  EXPECT_NEAR(cs.start.y, 1.25, 1e-12);
  EXPECT_NEAR(cs.start.moved, std::hypot(0.15, 0.05), 1e-12);
  EXPECT_NEAR(cs.start.turned_degrees, -7, 1e-9);
  EXPECT_EQ(cs.goal.coords, (std::vector<index_t>{17, 16, 0})); // 352 deg -> 0 deg (wraps)
  EXPECT_NEAR(cs.goal.turned_degrees, 8, 1e-9);
}

namespace {

// The kinds of scenario that broke the centre test, written as scenario text: walls
// thinner than a cell at random angles, small posts, a non-convex obstacle, and a
// point robot, a rectangle, a long thin bar or an L-shaped robot.
std::string hard_scenario(std::mt19937_64& rng, int robot_kind, int orientations, int hood,
                          int layer) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ostringstream s;
  s.precision(17);
  s << "Workspace:\n0 16\n0 12\nObstacles:\n7\n";
  auto rect = [&](double cx, double cy, double len, double wid, double a) {
    s << "Rectangle\n";
    const double c = std::cos(a), n = std::sin(a);
    for (const auto& [px, py] : std::vector<std::pair<double, double>>{
             {-len / 2, -wid / 2}, {len / 2, -wid / 2}, {len / 2, wid / 2}, {-len / 2, wid / 2}})
      s << cx + c * px - n * py << " " << cy + n * px + c * py << "\n";
  };
  for (int i = 0; i < 3; ++i)
    rect(3 + 10 * u(rng), 2.5 + 7 * u(rng), 2 + 3 * u(rng), 0.5 * (0.05 + 0.4 * u(rng)),
         std::numbers::pi * u(rng));
  for (int i = 0; i < 3; ++i)
    rect(1 + 14 * u(rng), 1 + 10 * u(rng), 0.15, 0.15, std::numbers::pi * u(rng));
  const double lx = 4 + 8 * u(rng), ly = 3 + 6 * u(rng);
  s << "Polygon 6\n"
    << lx << " " << ly << "\n"
    << lx + 1.2 << " " << ly << "\n"
    << lx + 1.2 << " " << ly + 0.3 << "\n"
    << lx + 0.3 << " " << ly + 0.3 << "\n"
    << lx + 0.3 << " " << ly + 1.0 << "\n"
    << lx << " " << ly + 1.0 << "\n";
  s << "Robot:\n1\n";
  switch (robot_kind % 4) {
  case 0:
    s << "Rectangle\n.01 -.01\n.01 .01\n-.01 .01\n-.01 -.01\n";
    break;
  case 1:
    s << "Rectangle\n.6 -.25\n.6 .25\n-.4 .25\n-.4 -.25\n";
    break;
  case 2:
    s << "Rectangle\n1.4 -.04\n1.4 .04\n-1.1 .04\n-1.1 -.04\n";
    break;
  default:
    s << "Polygon 6\n-.2 -.2\n.8 -.2\n.8 .2\n.2 .2\n.2 .7\n-.2 .7\n";
  }
  const double start_theta = 360 * u(rng), goal_theta = 360 * u(rng);
  s << "Start:\n" << 1.5 + 2 * u(rng) << " " << 1.5 + 9 * u(rng) << " " << start_theta << "\n";
  s << "Goal:\n" << 12.5 + 2 * u(rng) << " " << 1.5 + 9 * u(rng) << " ";
  s << (orientations == 1 ? start_theta : goal_theta) << "\n";
  s << "Settings:\nresolution 0.5\norientations " << orientations << "\nneighbourhood " << hood
    << "\nprotective_layer " << layer << "\n";
  return s.str();
}

struct soundness_result {
  std::int64_t cell_violations = 0, motion_violations = 0;
  bool planned = false;
};

// Builds the C-space with the given cell test, runs the field, descends, and counts the
// violations the independent checks find (without failing: the caller decides).
soundness_result check_soundness(const scenario::scenario& sc, geometry::cell_test test) {
  const auto cs = planning::build_cspace(scenario::load(sc), 0, test);
  soundness_result r;
  const int per_axis = cs.grid.ntheta >= 18 ? 3 : 5;
  r.cell_violations =
      wenn::testing::free_cells_collide(cs.workspace, cs.robot, cs.grid, cs.occupancy, per_axis)
          .count;
  const planned p = plan(cs, stepper_mode::event, 2);
  if (p.path.empty()) return r;
  r.planned = true;
  r.motion_violations = wenn::testing::path_motion_collides(cs.workspace, cs.robot,
                                                            planning::to_world(cs, p.path), 24)
                            .count;
  return r;
}

} // namespace

TEST(holonomic, box_cells_make_every_motion_free_on_hard_scenarios) {
  std::mt19937_64 rng(4610);
  int found = 0;
  std::int64_t centre_cells = 0, centre_motions = 0;
  const int orientation_choices[] = {1, 8, 18, 36};
  for (int t = 0; t < 16; ++t) {
    const int orientations = orientation_choices[t % 4];
    const int hood = orientations == 1 ? 1 + t / 4 % 2 : 1 + t / 4 % 3;
    const std::string text = hard_scenario(rng, t / 4, orientations, hood, t % 2);
    SCOPED_TRACE(text);
    const auto sc = scenario::parse(text, "hard.ws");
    const auto cs = planning::build_cspace(scenario::load(sc), 0);
    const int per_axis = orientations >= 18 ? 3 : 5;
    const auto v =
        wenn::testing::free_cells_collide(cs.workspace, cs.robot, cs.grid, cs.occupancy, per_axis);
    EXPECT_EQ(v.count, 0) << v.first;
    const planned sweep = plan(cs, stepper_mode::sweep, 2);
    const planned event = plan(cs, stepper_mode::event, 1);
    ASSERT_EQ(sweep.activation, event.activation);
    ASSERT_EQ(sweep.path, event.path);
    if (!sweep.path.empty()) {
      ++found;
      check_path(cs, sweep);
    }
    // The test-only switch back to the thesis's centre test: the same checks find it out.
    const auto old = check_soundness(sc, geometry::cell_test::centre);
    centre_cells += old.cell_violations;
    centre_motions += old.motion_violations;
  }
  EXPECT_GE(found, 6);
  EXPECT_GT(centre_cells, 0);
  EXPECT_GT(centre_motions, 0);
}

TEST(holonomic, the_centre_test_walks_through_a_thin_wall_and_the_box_test_does_not) {
  // A wall 0.4 wide on a 0.5 grid closing the workspace: the centres at 9.75 and 10.25
  // both miss it.
  const std::string text =
      "Workspace:\n0 20\n0 10\nObstacles:\n1\nRectangle\n9.8 0\n10.2 0\n10.2 10\n9.8 10\n"
      "Robot:\n1\nRectangle\n.01 -.01\n.01 .01\n-.01 .01\n-.01 -.01\nStart:\n2 5 0\n"
      "Goal:\n18 5 0\nSettings:\nprotective_layer 0\n";
  const auto sc = scenario::parse(text, "wall.ws");
  const auto old = check_soundness(sc, geometry::cell_test::centre);
  EXPECT_TRUE(old.planned);
  EXPECT_GT(old.cell_violations, 0);
  EXPECT_GT(old.motion_violations, 0);
  const auto now = check_soundness(sc, geometry::cell_test::box);
  EXPECT_FALSE(now.planned);
  EXPECT_EQ(now.cell_violations, 0);
  // The diagonal staircase: a thin wall at 45 degrees, and a diagonal step between two
  // of its cells under the centre test.
  const std::string diagonal =
      "Workspace:\n0 12\n0 12\nObstacles:\n1\nRectangle\n-0.1 0.1\n0.1 -0.1\n12.1 11.9\n"
      "11.9 12.1\nRobot:\n1\nRectangle\n.01 -.01\n.01 .01\n-.01 .01\n-.01 -.01\n"
      "Start:\n2 10 0\nGoal:\n10 2 0\nSettings:\nprotective_layer 0\n";
  const auto dsc = scenario::parse(diagonal, "diagonal.ws");
  const auto dold = check_soundness(dsc, geometry::cell_test::centre);
  EXPECT_TRUE(dold.planned);
  EXPECT_GT(dold.motion_violations, 0);
  EXPECT_FALSE(check_soundness(dsc, geometry::cell_test::box).planned);
}

namespace {

// Cells of the corridor's two ends connected through free cells (8 neighbours), by a
// plain BFS of the test's own.
bool corridor_passable(const geometry::cspace_grid& g, const std::vector<std::uint8_t>& occ,
                       double cx, double cy, double phi, double half_length, double half_width) {
  auto along = [&](std::int64_t i, std::int64_t j, double& a, double& b) {
    const double x = g.x0 + static_cast<double>(i) * g.cell - cx;
    const double y = g.y0 + static_cast<double>(j) * g.cell - cy;
    a = x * std::cos(phi) + y * std::sin(phi);
    b = -x * std::sin(phi) + y * std::cos(phi);
  };
  std::vector<int> seen(occ.size(), 0);
  std::vector<std::int64_t> queue;
  for (std::int64_t i = 0; i < g.nx; ++i)
    for (std::int64_t j = 0; j < g.ny; ++j) {
      double a, b;
      along(i, j, a, b);
      const auto c = static_cast<std::size_t>(i * g.ny + j);
      if (occ[c] == 0 && std::abs(b) < half_width && a < -half_length) {
        seen[c] = 1;
        queue.push_back(static_cast<std::int64_t>(c));
      }
    }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::int64_t i = queue[q] / g.ny, j = queue[q] % g.ny;
    double a, b;
    along(i, j, a, b);
    if (a > half_length && std::abs(b) < half_width) return true;
    for (std::int64_t di = -1; di <= 1; ++di)
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        const std::int64_t ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= g.nx || jj >= g.ny) continue;
        const auto c = static_cast<std::size_t>(ii * g.ny + jj);
        if (occ[c] == 0 && !seen[c]) seen[c] = 1, queue.push_back(static_cast<std::int64_t>(c));
      }
  }
  return false;
}

} // namespace

// Completeness: a straight corridor at a fixed orientation along it, protective_layer 0,
// stays passable when it is wider than the robot's width across it by 2 cells when it
// is aligned with the grid, and by sqrt(5) = 2.236 cells in any direction (the box's
// own width across a corridor at angle phi is cell * (|cos| + |sin|), and a chain of
// cells needs cell * max(|cos|, |sin|) on top: at most sqrt(5) cells, at tan(phi) = 1/2).
TEST(holonomic, straight_corridors_stay_passable) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double cell = 0.5;
  for (int t = 0; t < 40; ++t) {
    const bool aligned = t < 10;
    const double phi = aligned ? std::numbers::pi / 2 * (t % 4) : std::numbers::pi * u(rng);
    const double width_cells = aligned ? 2.02 : 2.26;
    const double robot_w = t % 2 ? 0.02 : 0.3 + 0.4 * u(rng), robot_l = t % 2 ? 0.02 : 1.0;
    const double cx = 10 + u(rng), cy = 10 + u(rng);
    const double w = robot_w + width_cells * cell;
    geometry::workspace ws{0, 21, 0, 21, {}};
    // Two walls 0.1 thick, 40 long, either side of the corridor's centre line.
    for (const double side : {-1.0, 1.0}) {
      const double off = side * (w / 2 + 0.05);
      ws.obstacles.push_back(geometry::place({{-20, -0.05}, {20, -0.05}, {20, 0.05}, {-20, 0.05}},
                                             cx - off * std::sin(phi), cy + off * std::cos(phi),
                                             phi));
    }
    const geometry::polygon robot = {{-robot_l / 2, -robot_w / 2},
                                     {robot_l / 2, -robot_w / 2},
                                     {robot_l / 2, robot_w / 2},
                                     {-robot_l / 2, robot_w / 2}};
    geometry::cspace_grid g;
    g.cell = cell;
    g.nx = g.ny = 42;
    g.x0 = g.y0 = cell / 2;
    g.theta0 = phi;
    const auto occ = geometry::rasterise(ws, robot, g);
    SCOPED_TRACE("phi " + std::to_string(phi * 180 / std::numbers::pi) + " deg, width " +
                 std::to_string(w) + ", robot width " + std::to_string(robot_w));
    EXPECT_TRUE(corridor_passable(g, occ, cx, cy, phi, 6, w / 2));
    EXPECT_EQ(wenn::testing::free_cells_collide(ws, robot, g, occ, 3).count, 0);
  }
}
