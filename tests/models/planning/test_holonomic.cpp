// The holonomic planner on random scenarios and on the thesis cases 1-3: every path
// configuration is free when tested exactly against the polygons, successive ones are
// grid neighbours, activation strictly decreases, the path ends at the goal's cell,
// and both steppers give the same field and path.
#include "wenn/planning/holonomic.hpp"
#include "wenn/sapf/setup.hpp"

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
  p.weights.assign(f.weights().begin(), f.weights().end());
  if (cs.start_free && cs.goal_free)
    p.path = planning::descend(cs.field_shape, f.activation(), cs.start.cell, cs.neighbourhood);
  return p;
}

// Grid neighbours in the full neighbourhood: x, y differ by at most one, theta by at
// most one modulo ntheta, and at most two coordinates change (18 in 3-D, 8 in 2-D).
bool grid_neighbours(const shape& s, index_t a, index_t b) {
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
  return changed >= 1 && changed <= 2;
}

void check_path(const planning::cspace& cs, const planned& p) {
  ASSERT_FALSE(p.path.empty());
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
      EXPECT_TRUE(grid_neighbours(cs.field_shape, p.path[k - 1], p.path[k])) << "step " << k;
      EXPECT_LT(p.activation[static_cast<std::size_t>(p.path[k])],
                p.activation[static_cast<std::size_t>(p.path[k - 1])])
          << "step " << k;
    }
  }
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
  s << "Start:\n" << 0.5 + 19 * u(rng) << " " << 0.5 + 15 * u(rng) << " " << 360 * u(rng) << "\n";
  s << "Goal:\n" << 0.5 + 19 * u(rng) << " " << 0.5 + 15 * u(rng) << " " << 360 * u(rng) << "\n";
  s << "Settings:\nresolution 0.5\norientations " << orientations
    << "\nneighbourhood 2\nprotective_layer " << static_cast<int>(u(rng) * 2) << "\n";
  return s.str();
}

} // namespace

TEST(holonomic, random_scenarios_give_free_descending_neighbour_paths) {
  std::mt19937_64 rng(2026);
  int found = 0;
  for (int t = 0; t < 24; ++t) {
    const int orientations = t % 3 == 0 ? 1 : (t % 3 == 1 ? 8 : 12);
    const std::string text = random_scenario(rng, orientations);
    SCOPED_TRACE(text);
    const auto sc = scenario::parse(text, "random.ws");
    const auto cs = planning::build_cspace(sc, 0);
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
  const auto cs = planning::build_cspace(sc, 0);
  EXPECT_EQ(cs.start.coords, (std::vector<index_t>{2, 2, 2})); // 47 deg -> 40 deg
  EXPECT_NEAR(cs.start.x, 1.25, 1e-12);
  EXPECT_NEAR(cs.start.y, 1.25, 1e-12);
  EXPECT_NEAR(cs.start.moved, std::hypot(0.15, 0.05), 1e-12);
  EXPECT_NEAR(cs.start.turned_degrees, -7, 1e-9);
  EXPECT_EQ(cs.goal.coords, (std::vector<index_t>{17, 16, 0})); // 352 deg -> 0 deg (wraps)
  EXPECT_NEAR(cs.goal.turned_degrees, 8, 1e-9);
}
