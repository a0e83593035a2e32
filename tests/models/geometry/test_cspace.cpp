// The box test of cspace.hpp against exact polygon tests: every cell it leaves free is
// free over its whole box (sampled at corners, edges and inside, theta included), on
// random scenes of the kinds that broke the thesis's centre test (walls thinner than a
// cell at random angles, long thin robots among small posts, point robots, non-convex
// obstacles and robots), at 1, 8, 18 and 36 orientations. The same checks run on the
// centre test must find violations: they can fail.
#include "wenn/geometry/cspace.hpp"

#include "../soundness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace {

namespace geo = wenn::geometry;
using geo::point;
using geo::polygon;
constexpr double pi = std::numbers::pi;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

polygon rectangle(double w, double h, double ox = 0, double oy = 0) {
  return {{-w / 2 - ox, -h / 2 - oy},
          {w / 2 - ox, -h / 2 - oy},
          {w / 2 - ox, h / 2 - oy},
          {-w / 2 - ox, h / 2 - oy}};
}

// A rectangle of length len and width wid centred at c, turned by a.
polygon bar(point c, double len, double wid, double a) {
  return geo::place(rectangle(len, wid), c.x(), c.y(), a);
}

struct scene {
  geo::workspace ws;
  polygon robot;
  geo::cspace_grid grid;
};

geo::cspace_grid tiling(const geo::workspace& ws, double cell, std::int64_t ntheta, double theta0) {
  geo::cspace_grid g;
  g.cell = cell;
  g.nx = std::llround((ws.xmax - ws.xmin) / cell);
  g.ny = std::llround((ws.ymax - ws.ymin) / cell);
  g.x0 = ws.xmin + cell / 2;
  g.y0 = ws.ymin + cell / 2;
  g.ntheta = ntheta;
  g.theta0 = theta0;
  g.dtheta = ntheta > 1 ? 2 * pi / static_cast<double>(ntheta) : 0;
  return g;
}

// Thin walls (0.05 to 0.45 of a cell wide) at random angles, small posts, a non-convex
// obstacle, and one of four robots: a point, a rotating rectangle, a long thin bar, an L.
scene random_scene(std::mt19937_64& rng, int kind, std::int64_t ntheta) {
  scene s;
  s.ws = {0, 12, 0, 10, {}};
  const double cell = 0.5;
  for (int n = 0; n < 3; ++n)
    s.ws.obstacles.push_back(bar({uniform(rng, 2, 10), uniform(rng, 2, 8)}, uniform(rng, 2, 5),
                                 cell * uniform(rng, 0.05, 0.45), uniform(rng, 0, pi)));
  for (int n = 0; n < 3; ++n)
    s.ws.obstacles.push_back(
        bar({uniform(rng, 1, 11), uniform(rng, 1, 9)}, 0.15, 0.15, uniform(rng, 0, pi)));
  const point c(uniform(rng, 3, 9), uniform(rng, 3, 7));
  s.ws.obstacles.push_back(
      geo::place({{0, 0}, {1.2, 0}, {1.2, 0.3}, {0.3, 0.3}, {0.3, 1.0}, {0, 1.0}}, c.x(), c.y(),
                 uniform(rng, 0, 2 * pi)));
  switch (kind % 4) {
  case 0:
    s.robot = rectangle(0.02, 0.02);
    break;
  case 1:
    s.robot = rectangle(uniform(rng, 0.8, 1.6), uniform(rng, 0.3, 0.8), 0.1, 0);
    break;
  case 2:
    s.robot = rectangle(uniform(rng, 2.5, 3.5), 0.08, uniform(rng, -0.5, 0.5), 0);
    break;
  default:
    s.robot = {{-0.2, -0.2}, {1.0, -0.2}, {1.0, 0.2}, {0.2, 0.2}, {0.2, 0.8}, {-0.2, 0.8}};
  }
  s.grid = tiling(s.ws, cell, ntheta, ntheta > 1 ? 0 : uniform(rng, 0, 2 * pi));
  return s;
}

TEST(cspace, box_cells_are_free_over_their_whole_box) {
  std::mt19937_64 rng(1010);
  std::int64_t centre_violations = 0;
  for (std::int64_t ntheta : {1, 8, 18, 36}) {
    for (int kind = 0; kind < 4; ++kind) {
      SCOPED_TRACE("orientations " + std::to_string(ntheta) + ", robot kind " +
                   std::to_string(kind));
      const scene s = random_scene(rng, kind, ntheta);
      const auto box = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::box);
      const auto centre = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::centre);
      const int per_axis = ntheta >= 18 ? 3 : 5;
      const auto v = wenn::testing::free_cells_collide(s.ws, s.robot, s.grid, box, per_axis);
      EXPECT_EQ(v.count, 0) << v.first;
      centre_violations +=
          wenn::testing::free_cells_collide(s.ws, s.robot, s.grid, centre, per_axis).count;
      // The box holds its centre: whatever the centre test blocks, the box test blocks.
      std::int64_t free = 0;
      for (std::size_t c = 0; c < box.size(); ++c) {
        if (centre[c] != 0) {
          EXPECT_NE(box[c], 0) << "cell " << c;
        }
        free += box[c] == 0;
      }
      // Sound but not useless: a good part of the space stays free (the 3-long bar
      // among three walls has the least room).
      EXPECT_GT(free, static_cast<std::int64_t>(box.size()) / 10);
    }
  }
  // The same check catches the thesis's centre test on these scenes.
  EXPECT_GT(centre_violations, 0);
}

TEST(cspace, a_wall_thinner_than_a_cell_blocks_the_cells_it_crosses) {
  // x in [9.8, 10.2] on a 0.5 grid: the centres at 9.75 and 10.25 both miss it.
  scene s;
  s.ws = {0, 20, 0, 10, {{{9.8, 0}, {10.2, 0}, {10.2, 10}, {9.8, 10}}}};
  s.robot = rectangle(0.02, 0.02);
  s.grid = tiling(s.ws, 0.5, 1, 0);
  const auto centre = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::centre);
  const auto box = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::box);
  for (std::int64_t j = 1; j + 1 < s.grid.ny; ++j) {
    for (std::int64_t i : {19, 20}) { // centres 9.75 and 10.25
      const auto c = static_cast<std::size_t>(i * s.grid.ny + j);
      EXPECT_EQ(centre[c], 0) << i << ' ' << j;
      EXPECT_EQ(box[c], 1) << i << ' ' << j;
    }
    EXPECT_EQ(box[static_cast<std::size_t>(18 * s.grid.ny + j)], 0) << j; // 9.25: clear
    EXPECT_EQ(box[static_cast<std::size_t>(21 * s.grid.ny + j)], 0) << j; // 10.75: clear
  }
}

TEST(cspace, a_long_robot_cannot_sweep_through_a_post_between_orientations) {
  // A bar 4 long turning about its centre, a post 1.2 from the centre at 10 degrees:
  // free at 0 and at 20 degrees, hit at 10. The centre is that of cell (12, 10).
  scene s;
  const point centre(6.25, 5.25);
  const point post = centre + 1.2 * point(std::cos(pi / 18), std::sin(pi / 18));
  s.ws = {0, 12, 0, 10, {bar(post, 0.05, 0.05, 0)}};
  s.robot = rectangle(4, 0.05);
  s.grid = tiling(s.ws, 0.5, 18, 0);
  const geo::exact_collision_checker exact(s.ws, s.robot);
  ASSERT_FALSE(exact.in_collision(6.25, 5.25, 0));
  ASSERT_FALSE(exact.in_collision(6.25, 5.25, pi / 9));
  ASSERT_TRUE(exact.in_collision(6.25, 5.25, pi / 18));
  const auto centres = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::centre);
  const auto box = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::box);
  const auto v = wenn::testing::free_cells_collide(s.ws, s.robot, s.grid, box, 5);
  EXPECT_EQ(v.count, 0) << v.first;
  // The cell at (6.25, 5.25) between layers 0 and 1: one of the two is blocked, since
  // the motion from one to the other passes through the post.
  const std::size_t c0 = static_cast<std::size_t>((12 * s.grid.ny + 10) * 18);
  EXPECT_TRUE(box[c0] != 0 || box[c0 + 1] != 0);
  // The centre test leaves both free: the step between them is the sweep through it.
  EXPECT_EQ(centres[c0], 0);
  EXPECT_EQ(centres[c0 + 1], 0);
}

TEST(cspace, the_cover_bounds_the_sweep_of_the_farthest_vertex) {
  geo::cspace_grid g;
  g.cell = 0.5;
  g.ntheta = 18;
  g.dtheta = 2 * pi / 18;
  const polygon robot = rectangle(4, 1); // reach sqrt(4 + 0.25)
  const auto cover = geo::cover_of(robot, g);
  const double step = g.dtheta / cover.sub_angles;
  EXPECT_LE(cover.margin, g.cell / 16 + 1e-12);
  EXPECT_NEAR(cover.margin, 2 * std::sqrt(4.25) * std::sin(step / 4), 1e-12);
  g.ntheta = 1;
  g.dtheta = 0;
  EXPECT_EQ(geo::cover_of(robot, g).sub_angles, 1);
  EXPECT_EQ(geo::cover_of(robot, g).margin, 0);
}

TEST(cspace, the_border_is_exact_over_the_box) {
  // A bar along x, 2 long, at 0 degrees with 4 orientations (box theta in [-45, 45]):
  // its swept x-extent is +-1 (reached at 0), its y-extent +-sin(45) (at the ends).
  scene s;
  s.ws = {0, 10, 0, 10, {}};
  s.robot = {{-1, 0}, {1, 0}, {1, 1e-6}, {-1, 1e-6}};
  s.grid = tiling(s.ws, 0.5, 4, 0);
  const auto box = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::box);
  const auto v = wenn::testing::free_cells_collide(s.ws, s.robot, s.grid, box, 7);
  EXPECT_EQ(v.count, 0) << v.first;
  auto blocked = [&](std::int64_t i, std::int64_t j) {
    return box[static_cast<std::size_t>((i * s.grid.ny + j) * 4)] != 0;
  };
  // x: centre 1.25 with half cell 0.25 reaches 1.0 - 1 = 0: touches the border.
  EXPECT_TRUE(blocked(2, 10));
  EXPECT_FALSE(blocked(3, 10)); // 1.75 - 0.25 - 1 = 0.5 > 0
  // y: sin(45) = 0.707 plus 0.25: centre 0.75 touches nothing above 0 (0.75 - 0.957 < 0).
  EXPECT_TRUE(blocked(10, 1));
  EXPECT_FALSE(blocked(10, 2)); // 1.25 - 0.957 > 0
}

} // namespace
