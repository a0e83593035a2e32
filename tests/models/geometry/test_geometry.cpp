// Tests for wenn::geometry's polygons: placing the robot, area, convexity and hull, the
// predicates, the exact orientation, and C-obstacles from type A / B contacts (section
// 4.2) against the Minkowski sum and against direct intersection. Random cases use fixed
// seeds. The convex decomposition is tested in test_convex_pieces.cpp, the raster and the
// protective layer in test_cspace.cpp.
#include "geometry_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

using namespace geometry_harness;

// ---- Basics -------------------------------------------------------------------------

TEST(geometry, place_rotates_counter_clockwise_about_the_reference_point) {
  const polygon p = geo::place({{1, 0}, {0, 2}}, 2, 3, pi / 2);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_NEAR(p[0].x(), 2, 1e-15);
  EXPECT_NEAR(p[0].y(), 4, 1e-15);
  EXPECT_NEAR(p[1].x(), 0, 1e-15);
  EXPECT_NEAR(p[1].y(), 3, 1e-15);
}

TEST(geometry, area_convexity_and_hull) {
  const polygon square{{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_DOUBLE_EQ(geo::signed_area(square), 4);
  EXPECT_DOUBLE_EQ(geo::signed_area(reversed(square)), -4);
  EXPECT_TRUE(geo::is_convex(square));
  EXPECT_TRUE(geo::is_convex(reversed(square)));
  EXPECT_TRUE(geo::is_convex({{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}})); // straight vertex
  EXPECT_FALSE(geo::is_convex({{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}}));
  EXPECT_FALSE(geo::is_convex({{0, 0}, {1, 0}, {2, 0}})); // no area
  polygon pentagram;
  for (int i = 0; i < 5; ++i)
    pentagram.push_back({std::cos(4 * pi * i / 5), std::sin(4 * pi * i / 5)});
  EXPECT_FALSE(geo::is_convex(pentagram)); // all turns left, but it winds twice

  const polygon hull =
      geo::convex_hull({{1, 1}, {0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {0, 1}, {2, 2}});
  EXPECT_TRUE(same_polygon(hull, square, 0));
  expect_strictly_convex_ccw(hull);
}

TEST(geometry, predicates_are_closed) {
  const polygon a{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(geo::intersects(a, {{1, 0}, {2, 0}, {2, 1}, {1, 1}}));     // shared edge
  EXPECT_TRUE(geo::intersects(a, reversed({{1, 1}, {2, 1}, {2, 2}})));   // shared corner
  EXPECT_FALSE(geo::intersects(a, {{1 + 1e-12, 0}, {2, 0}, {2, 1}}));    // a hair apart
  EXPECT_TRUE(geo::intersects(a, {{0.2, 0.2}, {0.4, 0.2}, {0.3, 0.4}})); // inside
  EXPECT_TRUE(geo::contains(a, {1, 0.5}));
  EXPECT_TRUE(geo::contains(reversed(a), {1, 1}));
  EXPECT_TRUE(geo::contains(a, {0.5, 0.5}));
  EXPECT_FALSE(geo::contains(a, {1 + 1e-12, 0.5}));
}

TEST(geometry, invalid_polygons_are_reported) {
  EXPECT_EQ(geo::polygon_problem({{0, 0}, {1, 0}, {0, 1}}), "");
  EXPECT_NE(geo::polygon_problem({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), ""); // bow tie
  EXPECT_NE(geo::polygon_problem({{0, 0}, {1, 0}}), "");
  EXPECT_NE(geo::polygon_problem({{0, 0}, {1, 0}, {NAN, 1}}), "");
  EXPECT_THROW(geo::convex_pieces({{0, 0}, {1, 1}, {1, 0}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(geo::c_obstacle({{0, 0}, {2, 0}, {1, 0.5}, {2, 2}, {0, 2}}, 0, rectangle(1, 1)),
               std::invalid_argument);
}

// The sign of (b - a) x (c - a) in integers, the coordinates taken as whole multiples of
// the least significant bit of the smallest; false when they are too far apart in
// magnitude for 128 bits.
bool integer_orientation(point a, point b, point c, int& sign) {
  int k = -2000; // scaled by 2^k, every coordinate is a whole number
  for (double v : {a.x(), a.y(), b.x(), b.y(), c.x(), c.y()}) {
    int e = 0;
    std::frexp(v, &e);
    if (v != 0) k = std::max(k, 53 - e);
  }
  __int128 w[6];
  int i = 0;
  for (double v : {a.x(), a.y(), b.x(), b.y(), c.x(), c.y()}) {
    const double scaled = std::ldexp(v, k);
    if (!(std::abs(scaled) < 0x1p62)) return false; // products might not fit
    EXPECT_EQ(scaled, std::trunc(scaled));
    w[i++] = static_cast<__int128>(scaled);
  }
  const __int128 det = (w[2] - w[0]) * (w[5] - w[1]) - (w[3] - w[1]) * (w[4] - w[0]);
  sign = (det > 0) - (det < 0);
  return true;
}

// Nearly and exactly collinear triples, tiny and huge and far from the origin, where the
// rounded cross product often has the wrong sign, against integer arithmetic.
TEST(geometry, orientation_is_exact) {
  std::mt19937_64 rng(4208);
  int checked = 0, rounded_wrong = 0, collinear = 0;
  const auto check = [&](point a, point b, point c) {
    int expected = 0;
    if (!integer_orientation(a, b, c, expected)) return;
    ++checked;
    ASSERT_EQ(geo::orientation(a, b, c), expected)
        << a.transpose() << ", " << b.transpose() << ", " << c.transpose();
    ASSERT_EQ(geo::orientation(b, c, a), expected);
    ASSERT_EQ(geo::orientation(c, a, b), expected);
    ASSERT_EQ(geo::orientation(b, a, c), -expected);
    ASSERT_EQ(geo::orientation(c, b, a), -expected);
    const double rounded = turn(a, b, c);
    rounded_wrong += ((rounded > 0) - (rounded < 0)) != expected;
    collinear += expected == 0;
  };
  for (int n = 0; n < 50000; ++n) {
    // About an offset up to 1e7, within a fraction of it; then c near the line through
    // a and b (rounded onto it, then moved by a few ulps or not at all), and all of it
    // scaled by a power of two.
    const double magnitude = std::pow(10, uniform(rng, 0, 7));
    const auto coordinate = [&](double offset, double spread) {
      return offset + uniform(rng, -spread, spread);
    };
    const double ox = magnitude * uniform(rng, -1, 1), oy = magnitude * uniform(rng, -1, 1);
    const double spread = std::pow(10, uniform(rng, -3, 0)) * magnitude;
    const point a{coordinate(ox, spread), coordinate(oy, spread)};
    const point b{coordinate(ox, spread), coordinate(oy, spread)};
    const double t = uniform(rng, -2, 3);
    point c = a + t * (b - a);
    for (int m = uniform_int(rng, 0, 3) * uniform_int(rng, 0, 1); m > 0; --m) {
      const int axis = uniform_int(rng, 0, 1);
      c[axis] = std::nextafter(c[axis], uniform_int(rng, 0, 1) ? 1e300 : -1e300);
    }
    const int k = uniform_int(rng, -200, 200);
    const auto scaled = [k](point p) { return point(std::ldexp(p.x(), k), std::ldexp(p.y(), k)); };
    check(scaled(a), scaled(b), scaled(c));
    // Whole numbers of up to 50 bits: exactly collinear triples too.
    const auto whole = [&](std::int64_t range) {
      return static_cast<double>(std::uniform_int_distribution<std::int64_t>(-range, range)(rng));
    };
    const std::int64_t s = std::int64_t{1} << uniform_int(rng, 1, 40);
    const double o = whole(std::int64_t{1} << 49);
    const point ia{o + whole(s), o + whole(s)}, ib{o + whole(s), o + whole(s)};
    const point ic{std::round(ia.x() + t * (ib.x() - ia.x())) + whole(2) * uniform_int(rng, 0, 1),
                   std::round(ia.y() + t * (ib.y() - ia.y())) + whole(2) * uniform_int(rng, 0, 1)};
    check(scaled(ia), scaled(ib), scaled(ic));
    // Three points of a grid line (or next to it) turned as a polygon is turned: collinear
    // only up to rounding.
    const double angle = uniform(rng, 0, 2 * pi), cs = std::cos(angle), sn = std::sin(angle);
    const auto turned_point = [&](double x, double y) {
      return point(cs * x - sn * y, sn * x + cs * y);
    };
    const double y = uniform_int(rng, -20, 20), off = uniform_int(rng, 0, 1) * uniform(rng, 0, 2);
    check(turned_point(uniform_int(rng, -20, 20), y), turned_point(uniform_int(rng, -20, 20), y),
          turned_point(uniform_int(rng, -20, 20), y + off * 1e-15));
  }
  EXPECT_GT(checked, 140000);     // the rest too far apart in magnitude for the reference
  EXPECT_GT(rounded_wrong, 3000); // the cases are hard ones
  EXPECT_GT(collinear, 3000);
  // Shewchuk's example: a point moved by ulps about 0.5 against the line y = x through
  // (12, 12) and (24, 24), which the rounded cross product gets wrong in patches.
  const double ulp = 0x1p-53;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) check({0.5 + i * ulp, 0.5 + j * ulp}, {12, 12}, {24, 24});
}

// ---- C-obstacles ----------------------------------------------------------------------

// The C-obstacle is obstacle ⊕ (−R·robot): the hull of all vertex sums o_i − R·r_j.
void check_against_vertex_sums(std::mt19937_64& rng, const polygon& robot) {
  const polygon obstacle =
      random_convex(rng, uniform(rng, -5, 5), uniform(rng, -5, 5), uniform(rng, 0.2, 3));
  const double theta = uniform(rng, -2 * pi, 2 * pi);
  const polygon cob =
      geo::c_obstacle(any_orientation(rng, robot), theta, any_orientation(rng, obstacle));
  std::vector<point> sums;
  const double c = std::cos(theta), s = std::sin(theta);
  for (const point& o : obstacle)
    for (const point& r : robot)
      sums.push_back({o.x() - (c * r.x() - s * r.y()), o.y() - (s * r.x() + c * r.y())});
  const polygon expected = geo::convex_hull(sums);
  expect_strictly_convex_ccw(cob);
  EXPECT_TRUE(same_polygon(cob, expected, 1e-9))
      << "robot " << robot.size() << " vertices, obstacle " << obstacle.size() << ", theta "
      << theta;
}

TEST(geometry, c_obstacle_of_a_rectangle_is_the_hull_of_vertex_sums) {
  std::mt19937_64 rng(4201);
  for (int n = 0; n < 400; ++n) {
    const polygon robot = rectangle(uniform(rng, 0.1, 4), uniform(rng, 0.1, 4), uniform(rng, -1, 1),
                                    uniform(rng, -1, 1));
    check_against_vertex_sums(rng, robot);
  }
}

TEST(geometry, c_obstacle_of_a_triangle_and_a_convex_robot) {
  std::mt19937_64 rng(4202);
  for (int n = 0; n < 200; ++n) {
    polygon tri;
    do {
      tri = {{uniform(rng, -2, 2), uniform(rng, -2, 2)},
             {uniform(rng, -2, 2), uniform(rng, -2, 2)},
             {uniform(rng, -2, 2), uniform(rng, -2, 2)}};
    } while (std::abs(geo::signed_area(tri)) < 0.05);
    check_against_vertex_sums(rng, tri);
    check_against_vertex_sums(rng, random_convex(rng, uniform(rng, -1, 1), 0, 1.5));
  }
}

TEST(geometry, c_obstacle_merges_parallel_contacts) {
  // Square robot on a rectangle at theta 0: every edge is a type A and a type B contact at
  // once, and the C-obstacle is the rectangle grown by the robot, 4 vertices.
  // Every starting vertex and orientation of both: ties for the lowest vertex everywhere.
  polygon robot = rectangle(2, 2), obstacle{{0, 0}, {2, 0}, {2, 1}, {0, 1}};
  for (int r = 0; r < 8; ++r) {
    for (int o = 0; o < 8; ++o) {
      const polygon cob = geo::c_obstacle(robot, 0, obstacle);
      EXPECT_TRUE(same_polygon(cob, {{-1, -1}, {3, -1}, {3, 2}, {-1, 2}}, 1e-15)) << r << o;
      expect_strictly_convex_ccw(cob);
      std::rotate(obstacle.begin(), obstacle.begin() + 1, obstacle.end());
      if (o == 3) obstacle = reversed(obstacle);
    }
    std::rotate(robot.begin(), robot.begin() + 1, robot.end());
    if (r == 3) robot = reversed(robot);
  }
  // Triangles with horizontal bottom edges (the robot's after reflection), from every
  // starting vertex: the walk must start from the lowest-then-leftmost pair.
  polygon tri_robot{{-1, 0.5}, {1, 0.5}, {0.3, -1}}, tri_obstacle{{0, 0}, {2, 0}, {1.4, 1}};
  std::vector<point> sums;
  for (const point& o : tri_obstacle)
    for (const point& v : tri_robot) sums.push_back({o.x() - v.x(), o.y() - v.y()});
  const polygon expected = geo::convex_hull(sums);
  for (int r = 0; r < 6; ++r) {
    for (int o = 0; o < 6; ++o) {
      EXPECT_TRUE(same_polygon(geo::c_obstacle(tri_robot, 0, tri_obstacle), expected, 1e-15))
          << r << o;
      std::rotate(tri_obstacle.begin(), tri_obstacle.begin() + 1, tri_obstacle.end());
      if (o == 2) tri_obstacle = reversed(tri_obstacle);
    }
    std::rotate(tri_robot.begin(), tri_robot.begin() + 1, tri_robot.end());
    if (r == 2) tri_robot = reversed(tri_robot);
  }
  // The reflection: a robot lying to the right of its reference point is blocked when the
  // reference point is left of the obstacle.
  const polygon right{{1, -0.5}, {2, -0.5}, {2, 0.5}, {1, 0.5}};
  const polygon cob2 = geo::c_obstacle(right, 0, {{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  EXPECT_TRUE(same_polygon(cob2, {{-2, -0.5}, {0, -0.5}, {0, 1.5}, {-2, 1.5}}, 1e-15));
}

TEST(geometry, c_obstacle_contains_exactly_the_touching_placements) {
  std::mt19937_64 rng(4203);
  int inside = 0, outside = 0;
  for (int n = 0; n < 150; ++n) {
    const polygon robot = uniform_int(rng, 0, 1)
                              ? rectangle(uniform(rng, 0.2, 3), uniform(rng, 0.2, 3),
                                          uniform(rng, -1, 1), uniform(rng, -1, 1))
                              : random_convex(rng, uniform(rng, -1, 1), 0, 1.5);
    const polygon obstacle = random_convex(rng, 0, 0, uniform(rng, 0.3, 3));
    const double theta = uniform(rng, 0, 2 * pi);
    const polygon cob = geo::c_obstacle(robot, theta, any_orientation(rng, obstacle));
    double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
    for (const point& v : cob) {
      xmin = std::min(xmin, v.x()), xmax = std::max(xmax, v.x());
      ymin = std::min(ymin, v.y()), ymax = std::max(ymax, v.y());
    }
    for (int m = 0; m < 60; ++m) {
      const point q{uniform(rng, xmin - 1, xmax + 1), uniform(rng, ymin - 1, ymax + 1)};
      if (boundary_distance(cob, q) < 1e-7) continue;
      const bool in = geo::contains(cob, q);
      ASSERT_EQ(in, geo::intersects(geo::place(robot, q.x(), q.y(), theta), obstacle))
          << "case " << n << " point (" << q.x() << ", " << q.y() << ")";
      ++(in ? inside : outside);
    }
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside, 1000);
}

} // namespace
