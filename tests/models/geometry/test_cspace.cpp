// The box test of cspace.hpp against exact polygon tests: every cell it leaves free is
// free over its whole box (sampled at corners, edges and inside, theta included), on
// random scenes of the kinds that broke the thesis's centre test (walls thinner than a
// cell at random angles, long thin robots among small posts, point robots, non-convex
// obstacles and robots), at 1, 8, 18 and 36 orientations. The same checks run on the
// centre test must find violations: they can fail. Then the centre test against the exact
// checker (section 4.6.1), the checker's clearance, and the protective layer against its
// definition.
#include "wenn/geometry/cspace.hpp"

#include "../soundness.hpp"
#include "geometry_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

namespace {

using namespace geometry_harness;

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

// ---- Rasterisation against the exact checker --------------------------------------------

// A random workspace: convex and star-shaped obstacles, a grid reaching a little past the
// border on every side, at coordinates that fall on nothing in particular.
scene random_star_scene(std::mt19937_64& rng, std::int64_t ntheta) {
  scene s;
  s.ws.xmin = uniform(rng, -1, 1);
  s.ws.xmax = s.ws.xmin + uniform(rng, 9, 12);
  s.ws.ymin = uniform(rng, -1, 1);
  s.ws.ymax = s.ws.ymin + uniform(rng, 9, 12);
  auto somewhere = [&](double margin) {
    return point{uniform(rng, s.ws.xmin + margin, s.ws.xmax - margin),
                 uniform(rng, s.ws.ymin + margin, s.ws.ymax - margin)};
  };
  for (int n = 0; n < 2; ++n) {
    const point c = somewhere(1);
    s.ws.obstacles.push_back(
        any_orientation(rng, random_convex(rng, c.x(), c.y(), uniform(rng, 0.5, 2))));
  }
  for (int n = 0; n < 2; ++n) {
    const point c = somewhere(1);
    polygon star;
    do star = random_star(rng, c.x(), c.y(), 0.3, uniform(rng, 1, 2.5), uniform_int(rng, 5, 12));
    while (!geo::polygon_problem(star).empty() || geo::is_convex(star));
    s.ws.obstacles.push_back(any_orientation(rng, star));
  }
  s.robot = any_orientation(rng, rectangle(uniform(rng, 0.5, 2.5), uniform(rng, 0.3, 1.2),
                                           uniform(rng, -0.3, 0.3), uniform(rng, -0.3, 0.3)));
  auto& g = s.grid;
  g.cell = uniform(rng, 0.2, 0.3);
  g.x0 = s.ws.xmin - uniform(rng, 1, 2);
  g.y0 = s.ws.ymin - uniform(rng, 1, 2);
  g.nx = static_cast<std::int64_t>((s.ws.xmax + 2 - g.x0) / g.cell);
  g.ny = static_cast<std::int64_t>((s.ws.ymax + 2 - g.y0) / g.cell);
  g.ntheta = ntheta;
  g.theta0 = uniform(rng, 0, 2 * pi);
  g.dtheta = ntheta > 1 ? 2 * pi / static_cast<double>(ntheta) : 0;
  return s;
}

// Every cell against the checker at its centre; returns the number blocked.
std::int64_t expect_matches_checker(const scene& s) {
  const auto occ = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::centre);
  const geo::exact_collision_checker checker(s.ws, s.robot);
  const auto& g = s.grid;
  EXPECT_EQ(occ.size(), static_cast<std::size_t>(g.nx * g.ny * g.ntheta));
  std::int64_t blocked = 0, wrong = 0;
  for (std::int64_t i = 0; i < g.nx; ++i)
    for (std::int64_t j = 0; j < g.ny; ++j)
      for (std::int64_t k = 0; k < g.ntheta; ++k) {
        const double x = g.x0 + static_cast<double>(i) * g.cell;
        const double y = g.y0 + static_cast<double>(j) * g.cell;
        const double theta = g.theta0 + static_cast<double>(k) * g.dtheta;
        const bool expected = checker.in_collision(x, y, theta);
        const bool got = occ[static_cast<std::size_t>((i * g.ny + j) * g.ntheta + k)] != 0;
        blocked += got;
        if (got != expected && ++wrong <= 5)
          ADD_FAILURE() << "cell " << i << ' ' << j << ' ' << k << ": rasterise " << got
                        << ", checker " << expected;
      }
  EXPECT_EQ(wrong, 0);
  return blocked;
}

TEST(cspace, rasterise_matches_the_exact_checker) {
  std::mt19937_64 rng(4206);
  for (std::int64_t ntheta : {1, 6}) {
    for (int n = 0; n < 6; ++n) {
      const scene s = random_star_scene(rng, ntheta);
      const std::int64_t blocked = expect_matches_checker(s);
      const std::int64_t cells = s.grid.nx * s.grid.ny * s.grid.ntheta;
      // Border and obstacles both present, but far from everything blocked.
      EXPECT_GT(blocked, cells / 3);
      EXPECT_LT(blocked, cells * 9 / 10);
    }
  }
}

TEST(cspace, rasterise_matches_the_exact_checker_for_a_non_convex_robot) {
  std::mt19937_64 rng(4207);
  scene s = random_star_scene(rng, 6);
  // An L-shaped robot, reference point inside the corner square.
  const double a = uniform(rng, 1, 2), b = uniform(rng, 0.3, 0.6);
  s.robot = any_orientation(rng, {{-b, -b}, {a, -b}, {a, b}, {b, b}, {b, a}, {-b, a}});
  expect_matches_checker(s);
}

// The checker's clearance (its own convex-piece distances) against Boost.Geometry's
// distance between the whole polygons and the vertices' distances to the border, at
// random poses in random scenes with star-shaped obstacles, for a rectangle and an
// L-shaped robot: equal up to rounding below the cap, the cap above it, and 0 exactly
// where in_collision says the robot collides.
TEST(cspace, clearance_is_the_distance_to_the_nearest_obstacle_or_border) {
  std::mt19937_64 rng(4208);
  int touching = 0, capped = 0, measured = 0;
  for (int n = 0; n < 6; ++n) {
    scene s = random_star_scene(rng, 1);
    if (n % 2 == 1) {
      const double a = uniform(rng, 1, 2), b = uniform(rng, 0.3, 0.6);
      s.robot = any_orientation(rng, {{-b, -b}, {a, -b}, {a, b}, {b, b}, {b, a}, {-b, a}});
    }
    const geo::exact_collision_checker checker(s.ws, s.robot);
    for (int t = 0; t < 400; ++t) {
      const double x = uniform(rng, s.ws.xmin, s.ws.xmax), y = uniform(rng, s.ws.ymin, s.ws.ymax);
      const double theta = uniform(rng, -pi, pi), cap = uniform(rng, 0.05, 3);
      const polygon placed = geo::place(s.robot, x, y, theta);
      double d = std::numeric_limits<double>::infinity();
      for (const point& v : placed)
        d = std::min(
            {d, v.x() - s.ws.xmin, s.ws.xmax - v.x(), v.y() - s.ws.ymin, s.ws.ymax - v.y()});
      d = std::max(d, 0.0);
      for (const polygon& o : s.ws.obstacles) d = std::min(d, geo::distance(placed, o));
      const double c = checker.clearance(x, y, theta, cap);
      EXPECT_EQ(c == 0, checker.in_collision(x, y, theta)) << x << " " << y << " " << theta;
      EXPECT_NEAR(c, std::min(d, cap), 1e-9) << x << " " << y << " " << theta;
      touching += c == 0;
      capped += c == cap;
      measured += c > 0 && c < cap;
    }
  }
  EXPECT_GT(touching, 200);
  EXPECT_GT(capped, 100);
  EXPECT_GT(measured, 200);
}

// Turned rectilinear obstacles and robot (collinear only up to rounding): their convex
// pieces' C-obstacles must still give exactly the checker's answers.
TEST(cspace, rasterise_matches_the_exact_checker_for_turned_rectilinear_shapes) {
  std::mt19937_64 rng(4210);
  scene s = random_star_scene(rng, 6);
  const auto placed = [](polygon p, double scale, double angle, point at) {
    for (point& v : p) v *= scale;
    p = turned(p, angle);
    for (point& v : p) v += at;
    return p;
  };
  const point middle{(s.ws.xmin + s.ws.xmax) / 2, (s.ws.ymin + s.ws.ymax) / 2};
  s.ws.obstacles = {placed(histogram(rng, 10), 0.3, pi / 6, middle + point(-3, -3)),
                    placed(staircase(rng, 8), 0.2, 1e-9, middle + point(1, -3)),
                    placed(random_comb(rng, 6), 0.25, 2, middle + point(0, 2))};
  s.robot = any_orientation(rng, placed(random_comb(rng, 3), 0.15, pi / 3, point(-0.4, -0.2)));
  for (const polygon& o : s.ws.obstacles) ASSERT_EQ(geo::polygon_problem(o), "");
  ASSERT_GT(geo::convex_pieces(s.robot).size(), 2u);
  expect_matches_checker(s);
}

TEST(cspace, rasterise_counts_touching_on_an_aligned_grid) {
  // Everything on multiples of 0.5, so cell centres fall exactly on C-obstacle edges and
  // on the shrunk border: touching must block in both, as in the checker.
  scene s;
  s.ws = {0, 10, 0, 8, {}};
  s.ws.obstacles.push_back({{3, 3}, {4, 3}, {4, 4}, {3, 4}});
  s.ws.obstacles.push_back({{6, 1}, {8, 1}, {8, 3}, {7, 3}, {7, 2}, {6, 2}}); // an L
  s.robot = rectangle(1, 1);
  s.grid = {21, 17, 1, 0, 0, 0.5, 0, 0};
  const auto occ = geo::rasterise(s.ws, s.robot, s.grid, geo::cell_test::centre);
  auto blocked = [&](double x, double y) {
    return occ[static_cast<std::size_t>(std::lround(x / 0.5) * 17 + std::lround(y / 0.5))] != 0;
  };
  EXPECT_TRUE(blocked(0.5, 4)); // touches the left border
  EXPECT_FALSE(blocked(1, 4));
  EXPECT_TRUE(blocked(9.5, 4));   // the right border
  EXPECT_TRUE(blocked(5, 7.5));   // the top border
  EXPECT_TRUE(blocked(2.5, 3.5)); // flush against the square's left edge
  EXPECT_TRUE(blocked(4.5, 4.5)); // corner to corner
  EXPECT_FALSE(blocked(2, 3.5));
  EXPECT_TRUE(blocked(6.5, 2.5)); // fills the L's notch exactly, touching both arms
  EXPECT_FALSE(blocked(6, 3));    // inside the L's notch, half a cell from both arms
  expect_matches_checker(s);
}

TEST(cspace, rasterise_thesis_case_three) {
  // Section 5.1.3: a 2 x 1 rectangle among 3 obstacles, 18 orientations of 20 degrees, a
  // 56 x 56 grid tiling the workspace.
  scene s;
  s.ws = {0, 28, 0, 28, {}};
  s.ws.obstacles.push_back({{5.1, 4.3}, {11.7, 4.9}, {10.2, 12.6}, {4.4, 10.1}});
  s.ws.obstacles.push_back({{15.3, 14.2}, {22.9, 16.1}, {19.8, 22.3}});
  s.ws.obstacles.push_back(
      {{6.2, 17.1}, {12.3, 17.4}, {12.1, 24.2}, {9.7, 24.3}, {9.9, 19.6}, {6.3, 19.4}});
  s.robot = rectangle(2, 1);
  s.grid = {56, 56, 18, 0.25, 0.25, 0.5, 0, 2 * pi / 18};
  expect_matches_checker(s);
}

// ---- Protective layer -----------------------------------------------------------------

struct grid_cells {
  geo::cspace_grid g;
  std::vector<std::uint8_t> occ;
  grid_cells(std::int64_t nx, std::int64_t ny, std::int64_t nt)
      : occ(static_cast<std::size_t>(nx * ny * nt), 0) {
    g.nx = nx, g.ny = ny, g.ntheta = nt;
  }
  std::uint8_t& at(std::int64_t i, std::int64_t j, std::int64_t k = 0) {
    return occ[static_cast<std::size_t>((i * g.ny + j) * g.ntheta + k)];
  }
};

TEST(cspace, protective_layer_in_the_plane) {
  for (int layers : {0, 1, 2}) {
    grid_cells c(9, 8, 1);
    c.at(4, 3) = 1;
    geo::add_protective_layer(c.occ, c.g, layers);
    for (std::int64_t i = 0; i < 9; ++i)
      for (std::int64_t j = 0; j < 8; ++j)
        EXPECT_EQ(c.at(i, j), std::max(std::abs(i - 4), std::abs(j - 3)) <= layers)
            << layers << " layers, cell " << i << ' ' << j;
  }
}

TEST(cspace, protective_layer_at_the_grid_edge_does_not_wrap) {
  grid_cells c(6, 5, 1);
  c.at(0, 4) = 1;
  geo::add_protective_layer(c.occ, c.g, 1);
  for (std::int64_t i = 0; i < 6; ++i)
    for (std::int64_t j = 0; j < 5; ++j) EXPECT_EQ(c.at(i, j), i <= 1 && j >= 3) << i << ' ' << j;

  grid_cells d(6, 5, 4);
  d.at(5, 0, 3) = 1;
  geo::add_protective_layer(d.occ, d.g, 1);
  for (std::int64_t i = 0; i < 6; ++i)
    for (std::int64_t j = 0; j < 5; ++j)
      for (std::int64_t k = 0; k < 4; ++k) {
        const std::int64_t di = i - 5, dj = j, dk = k == 0 ? 1 : k - 3; // theta wraps
        const bool expected =
            di >= -1 && dj <= 1 && std::abs(dk) <= 1 && (di != 0) + (dj != 0) + (dk != 0) <= 2;
        EXPECT_EQ(d.at(i, j, k), expected) << i << ' ' << j << ' ' << k;
      }
}

TEST(cspace, protective_layer_in_three_dimensions_wraps_theta) {
  // 18-neighbourhood steps change at most two coordinates by one, so `layers` steps reach
  // d exactly when max |d_i| <= layers and |d|_1 <= 2 layers. Theta is periodic (5 cells,
  // so offsets up to 2 are distinct).
  for (int layers : {1, 2}) {
    grid_cells c(9, 9, 5);
    c.at(4, 4, 0) = 1;
    geo::add_protective_layer(c.occ, c.g, layers);
    int count = 0;
    for (std::int64_t i = 0; i < 9; ++i)
      for (std::int64_t j = 0; j < 9; ++j)
        for (std::int64_t k = 0; k < 5; ++k) {
          const std::int64_t di = std::abs(i - 4), dj = std::abs(j - 4), dk = std::min(k, 5 - k);
          const bool expected = std::max({di, dj, dk}) <= layers && di + dj + dk <= 2 * layers;
          EXPECT_EQ(c.at(i, j, k), expected) << layers << " layers, " << i << ' ' << j << ' ' << k;
          count += c.at(i, j, k);
        }
    // 5^3 offsets less the 24 of type (2, 2, 1) and the 8 of (2, 2, 2).
    EXPECT_EQ(count, layers == 1 ? 19 : 125 - 24 - 8) << layers;
  }
}

TEST(cspace, protective_layer_checks_the_size) {
  grid_cells c(3, 3, 2);
  c.occ.pop_back();
  EXPECT_THROW(geo::add_protective_layer(c.occ, c.g, 1), std::invalid_argument);
}

// The protective layer by its definition, one cell at a time, to check the shifted-copy
// dilation against.
std::vector<std::uint8_t> layer_by_definition(const grid_cells& c) {
  const auto nx = c.g.nx, ny = c.g.ny, nt = c.g.ntheta;
  std::vector<std::uint8_t> out = c.occ;
  auto at = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    return static_cast<std::size_t>((i * ny + j) * nt + k);
  };
  for (std::int64_t i = 0; i < nx; ++i)
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t k = 0; k < nt; ++k)
        for (std::int64_t di = -1; di <= 1; ++di)
          for (std::int64_t dj = -1; dj <= 1; ++dj)
            for (std::int64_t dk = nt > 1 ? -1 : 0; dk <= (nt > 1 ? 1 : 0); ++dk) {
              const int changed = (di != 0) + (dj != 0) + (dk != 0);
              const std::int64_t ii = i + di, jj = j + dj, kk = (k + dk + nt) % nt;
              if (changed == 0 || changed == 3 || ii < 0 || jj < 0 || ii >= nx || jj >= ny)
                continue;
              if (c.occ[at(ii, jj, kk)]) out[at(i, j, k)] = 1;
            }
  return out;
}

TEST(cspace, protective_layer_equals_its_definition_on_random_grids) {
  std::mt19937_64 rng(518);
  for (int t = 0; t < 30; ++t) {
    grid_cells c(uniform_int(rng, 1, 12), uniform_int(rng, 1, 12),
                 t % 3 == 0 ? 1 : uniform_int(rng, 3, 9));
    for (auto& v : c.occ) v = uniform(rng, 0, 1) < 0.05;
    for (int layers = 1; layers <= 3; ++layers) {
      grid_cells want = c;
      for (int l = 0; l < layers; ++l) want.occ = layer_by_definition(want);
      grid_cells got = c;
      geo::add_protective_layer(got.occ, got.g, layers);
      EXPECT_EQ(got.occ, want.occ)
          << "grid " << c.g.nx << ' ' << c.g.ny << ' ' << c.g.ntheta << ", " << layers << " layers";
    }
  }
}

} // namespace
