// Tests for wenn::geometry: placing the robot, C-obstacles from type A / B contacts
// (section 4.2) against the Minkowski sum and against direct intersection, convex
// decomposition, rasterisation against the exact checker (section 4.6.1) and the
// protective layer. Random cases use fixed seeds.
#include "wenn/geometry/cspace.hpp"
#include "wenn/geometry/orientation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace geo = wenn::geometry;
using geo::point;
using geo::polygon;
constexpr double pi = std::numbers::pi;

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
int uniform_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

double turn(point a, point b, point c) {
  return (b.x() - a.x()) * (c.y() - b.y()) - (b.y() - a.y()) * (c.x() - b.x());
}

polygon reversed(polygon p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// Randomly one orientation or the other: every function must accept both.
polygon any_orientation(std::mt19937_64& rng, polygon p) {
  return uniform_int(rng, 0, 1) ? reversed(std::move(p)) : p;
}

// Convex hull of random points in a disc: a random convex polygon.
polygon random_convex(std::mt19937_64& rng, double cx, double cy, double r) {
  std::vector<point> pts;
  const int n = uniform_int(rng, 3, 12);
  while (true) {
    pts.clear();
    for (int i = 0; i < n; ++i) {
      const double a = uniform(rng, 0, 2 * pi), d = r * std::sqrt(uniform(rng, 0, 1));
      pts.push_back({cx + d * std::cos(a), cy + d * std::sin(a)});
    }
    polygon h = geo::convex_hull(pts);
    if (h.size() >= 3 && geo::signed_area(h) > 0.05 * r * r) return h;
  }
}

// Star-shaped about (cx, cy): sorted random angles, random radii. Simple by
// construction, and non-convex almost always.
polygon random_star(std::mt19937_64& rng, double cx, double cy, double rmin, double rmax, int n) {
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(uniform(rng, 0, 2 * pi));
  std::sort(angles.begin(), angles.end());
  polygon p;
  for (double a : angles) {
    const double r = uniform(rng, rmin, rmax);
    p.push_back({cx + r * std::cos(a), cy + r * std::sin(a)});
  }
  return p;
}

// A w x h rectangle whose reference point is (ox, oy) off its centre.
polygon rectangle(double w, double h, double ox = 0, double oy = 0) {
  return {{-w / 2 - ox, -h / 2 - oy},
          {w / 2 - ox, -h / 2 - oy},
          {w / 2 - ox, h / 2 - oy},
          {-w / 2 - ox, h / 2 - oy}};
}

// Same vertex cycle within tol, after making both counter-clockwise and starting b at
// the vertex nearest to a's first.
bool same_polygon(polygon a, polygon b, double tol) {
  if (a.size() != b.size() || a.empty()) return false;
  if (geo::signed_area(a) < 0) a = reversed(a);
  if (geo::signed_area(b) < 0) b = reversed(b);
  std::size_t start = 0;
  for (std::size_t i = 1; i < b.size(); ++i)
    if (std::hypot(b[i].x() - a[0].x(), b[i].y() - a[0].y()) <
        std::hypot(b[start].x() - a[0].x(), b[start].y() - a[0].y()))
      start = i;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const point q = b[(start + i) % b.size()];
    if (std::abs(q.x() - a[i].x()) > tol || std::abs(q.y() - a[i].y()) > tol) return false;
  }
  return true;
}

double segment_distance(point q, point a, point b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((q.x() - a.x()) * dx + (q.y() - a.y()) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(q.x() - (a.x() + t * dx), q.y() - (a.y() + t * dy));
}

double boundary_distance(const polygon& p, point q) {
  double d = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::min(d, segment_distance(q, p[i], p[(i + 1) % p.size()]));
  return d;
}

// Counter-clockwise, every turn strictly left: no repeated or collinear vertex.
void expect_strictly_convex_ccw(const polygon& p) {
  ASSERT_GE(p.size(), 3u);
  EXPECT_GT(geo::signed_area(p), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_GT(turn(p[(i + p.size() - 1) % p.size()], p[i], p[(i + 1) % p.size()]), 0)
        << "vertex " << i;
}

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

// ---- Convex decomposition -------------------------------------------------------------

// Separating axis: convex pieces have disjoint interiors iff an edge line of one has the
// whole other piece on its outer side (up to rounding).
bool interiors_disjoint(const polygon& a, const polygon& b, double tol) {
  auto separates = [tol](const polygon& p, const polygon& q) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const point e0 = p[i], e1 = p[(i + 1) % p.size()];
      bool all_out = true;
      for (const point& v : q) all_out = all_out && turn(e0, e1, v) <= tol;
      if (all_out) return true;
    }
    return false;
  };
  return separates(a, b) || separates(b, a);
}

// Returns the number of pieces.
std::size_t check_partition(std::mt19937_64& rng, const polygon& p, double scale) {
  const std::vector<polygon> pieces = geo::convex_pieces(p);
  EXPECT_FALSE(pieces.empty());
  // Hertel-Mehlhorn keeps a diagonal only when one of its ends would turn reflex without
  // it, at most two per reflex vertex: so at most 2 r + 1 pieces.
  const double orientation = geo::signed_area(p) > 0 ? 1 : -1;
  std::size_t reflex = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    reflex += orientation * turn(p[(i + p.size() - 1) % p.size()], p[i], p[(i + 1) % p.size()]) < 0;
  EXPECT_LE(pieces.size(), 2 * reflex + 1);
  double area = 0;
  for (const polygon& piece : pieces) {
    EXPECT_TRUE(geo::is_convex(piece));
    EXPECT_GT(geo::signed_area(piece), 0);
    area += geo::signed_area(piece);
    for (std::size_t i = 0; i < piece.size(); ++i) {
      EXPECT_GE(turn(piece[(i + piece.size() - 1) % piece.size()], piece[i],
                     piece[(i + 1) % piece.size()]),
                0);
      EXPECT_TRUE(std::any_of(p.begin(), p.end(), [&](point v) {
        return v.x() == piece[i].x() && v.y() == piece[i].y();
      })) << "pieces use the polygon's vertices";
    }
  }
  EXPECT_NEAR(area, std::abs(geo::signed_area(p)), 1e-9 * std::abs(geo::signed_area(p)));
  for (std::size_t a = 0; a < pieces.size(); ++a)
    for (std::size_t b = a + 1; b < pieces.size(); ++b)
      EXPECT_TRUE(interiors_disjoint(pieces[a], pieces[b], 1e-12 * scale * scale))
          << "pieces " << a << " and " << b;
  // The union is the polygon: a point is in p iff it is in some piece.
  for (int m = 0; m < 200; ++m) {
    const point q{uniform(rng, -scale, scale), uniform(rng, -scale, scale)};
    bool near = boundary_distance(p, q) < 1e-9 * scale;
    for (const polygon& piece : pieces) near = near || boundary_distance(piece, q) < 1e-9 * scale;
    if (near) continue;
    const bool in_some = std::any_of(pieces.begin(), pieces.end(),
                                     [&](const polygon& piece) { return geo::contains(piece, q); });
    EXPECT_EQ(geo::contains(p, q), in_some);
  }
  return pieces.size();
}

TEST(geometry, convex_pieces_partition_star_polygons) {
  std::mt19937_64 rng(4204);
  int split = 0;
  for (int n = 0; n < 500; ++n) {
    const polygon star = random_star(rng, 0, 0, 0.2, 5, uniform_int(rng, 4, 30));
    if (!geo::polygon_problem(star).empty()) continue; // two equal angles: not simple
    split += check_partition(rng, any_orientation(rng, star), 5) > 1;
  }
  EXPECT_GT(split, 400);
}

TEST(geometry, convex_pieces_partition_rectilinear_polygons) {
  // Axis-aligned combs: many collinear vertices, where ear clipping leaves straight
  // vertices behind.
  std::mt19937_64 rng(4205);
  for (int teeth = 1; teeth <= 6; ++teeth) {
    // Teeth of width 1 with gaps of width 1, down to y = 0 between them; x centred.
    const double half = teeth - 0.5;
    polygon comb{{-half, -2}, {half, -2}};
    for (int t = teeth - 1; t >= 0; --t) {
      const double x0 = 2 * t - half;
      comb.push_back({x0 + 1, 2});
      comb.push_back({x0, 2});
      if (t > 0) comb.push_back({x0, 0}), comb.push_back({x0 - 1, 0});
    }
    ASSERT_EQ(geo::polygon_problem(comb), "");
    check_partition(rng, any_orientation(rng, comb), half + 1);
  }
  const polygon l_shape{{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  check_partition(rng, l_shape, 4);
  EXPECT_EQ(geo::convex_pieces(l_shape).size(), 2u);
  const polygon square = rectangle(2, 2);
  const auto same = geo::convex_pieces(reversed(square));
  ASSERT_EQ(same.size(), 1u);
  EXPECT_TRUE(same_polygon(same[0], square, 0));
}

// The decomposition before the bucket grid and the remembered witnesses (every
// remaining vertex tested against every candidate ear, every piece searched for each
// diagonal), kept as the reference that the fast one must equal piece for piece: same
// ears, same merges, so plans do not change. Its turns are the library's exact ones: it
// checks the search, not the predicate.
std::vector<polygon> quadratic_convex_pieces(const polygon& input) {
  const auto turn = [](point a, point b, point c) { return geo::orientation(a, b, c); };
  const auto dot = [](point a, point b) { return a.x() * b.x() + a.y() * b.y(); };
  const auto nxt = [](std::size_t i, std::size_t n) { return i + 1 == n ? 0 : i + 1; };
  const auto prv = [](std::size_t i, std::size_t n) { return i == 0 ? n - 1 : i - 1; };
  const auto without_straight = [&](polygon p) {
    std::size_t i = 0, unchanged = 0;
    while (p.size() >= 3 && unchanged < p.size()) {
      const std::size_t n = p.size();
      i %= n;
      const point a = p[prv(i, n)], b = p[i], c = p[nxt(i, n)];
      if (turn(a, b, c) == 0 && dot(b - a, c - b) >= 0) {
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
        unchanged = 0;
      } else {
        ++i;
        ++unchanged;
      }
    }
    return p;
  };
  if (geo::is_convex(input)) return {geo::signed_area(input) < 0 ? reversed(input) : input};
  polygon q;
  for (const point& v : input)
    if (q.empty() || !(q.back() == v)) q.push_back(v);
  while (q.size() > 1 && q.front() == q.back()) q.pop_back();
  if (geo::signed_area(q) < 0) q = reversed(q);
  q = without_straight(q);
  // Ear clipping: the first ear from near the last one.
  std::vector<std::vector<std::size_t>> pieces;
  std::vector<std::pair<std::size_t, std::size_t>> diagonals;
  std::vector<std::size_t> ring(q.size());
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = i;
  std::size_t start = 0;
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    std::size_t chosen = n, first_convex = n;
    bool straight = false;
    for (std::size_t step = 0; step < n && chosen == n; ++step) {
      const std::size_t t = (start + step) % n;
      const point a = q[ring[prv(t, n)]], b = q[ring[t]], c = q[ring[nxt(t, n)]];
      const int tb = turn(a, b, c);
      if (tb == 0 && dot(b - a, c - b) > 0) {
        chosen = t;
        straight = true;
        break;
      }
      if (tb <= 0) continue;
      if (first_convex == n) first_convex = t;
      bool empty = true;
      for (std::size_t u = 0; u < n && empty; ++u) {
        if (u == t || u == prv(t, n) || u == nxt(t, n)) continue;
        const point v = q[ring[u]];
        if (turn(a, b, v) >= 0 && turn(b, c, v) >= 0 && turn(c, a, v) >= 0) empty = false;
      }
      if (empty) chosen = t;
    }
    if (chosen == n) chosen = first_convex;
    if (chosen == n) throw std::invalid_argument("no convex vertex");
    const std::size_t a = ring[prv(chosen, n)], b = ring[chosen], c = ring[nxt(chosen, n)];
    if (!straight) {
      pieces.push_back({a, b, c});
      diagonals.emplace_back(a, c);
    }
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(chosen));
    start = chosen == 0 ? 0 : chosen - 1;
  }
  if (turn(q[ring[0]], q[ring[1]], q[ring[2]]) > 0) pieces.push_back(ring);
  // Hertel-Mehlhorn, searching every piece for each diagonal.
  const auto find_edge = [&](const std::vector<std::size_t>& v, std::size_t a, std::size_t b) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (v[i] == a && v[nxt(i, v.size())] == b) return i;
    return v.size();
  };
  std::vector<bool> alive(pieces.size(), true);
  for (const auto& [a, b] : diagonals) {
    std::size_t pi = pieces.size(), qi = pieces.size(), pe = 0, qe = 0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (!alive[k]) continue;
      if (const std::size_t e = find_edge(pieces[k], a, b); e < pieces[k].size()) pi = k, pe = e;
      if (const std::size_t e = find_edge(pieces[k], b, a); e < pieces[k].size()) qi = k, qe = e;
    }
    if (pi == pieces.size() || qi == pieces.size() || pi == qi) continue;
    const auto& left = pieces[pi];
    const auto& right = pieces[qi];
    std::vector<std::size_t> merged;
    for (std::size_t k = 0; k < left.size(); ++k)
      merged.push_back(left[(pe + 1 + k) % left.size()]);
    for (std::size_t k = 0; k + 2 < right.size(); ++k)
      merged.push_back(right[(qe + 2 + k) % right.size()]);
    const std::size_t m = merged.size(), at_a = left.size() - 1;
    auto convex_at = [&](std::size_t i) {
      return turn(q[merged[prv(i, m)]], q[merged[i]], q[merged[nxt(i, m)]]) >= 0;
    };
    if (!convex_at(0) || !convex_at(at_a)) continue;
    pieces[pi] = std::move(merged);
    alive[qi] = false;
  }
  std::vector<polygon> out;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    if (!alive[k]) continue;
    polygon v;
    for (std::size_t i : pieces[k]) v.push_back(q[i]);
    out.push_back(without_straight(v));
  }
  return out;
}

// A comb of `teeth` teeth along x in [x0, x1], from y0 up to ytop with gaps down to ygap
// (2 + 4 teeth - 2 vertices), as the scenario files of tests/bad_inputs/ have.
polygon comb(double x0, double x1, double y0, double ytop, double ygap, int teeth) {
  const double w = (x1 - x0) / (2 * teeth);
  polygon v{{x0, y0}, {x1, y0}};
  double x = x1;
  for (int t = 0; t < teeth; ++t) {
    v.push_back({x, ytop});
    v.push_back({x - w, ytop});
    if (t + 1 < teeth) v.push_back({x - w, ygap}), v.push_back({x - 2 * w, ygap});
    x -= 2 * w;
  }
  return v;
}

// Bars of random whole heights on unit widths: many collinear vertices and vertices
// exactly on diagonals, where the closed ear test decides.
polygon histogram(std::mt19937_64& rng, int bars) {
  polygon v{{0, 0}, {static_cast<double>(bars), 0}};
  for (int b = bars - 1; b >= 0; --b) {
    const double h = uniform_int(rng, 1, 6);
    v.push_back({b + 1.0, h});
    v.push_back({static_cast<double>(b), h});
  }
  return v;
}

polygon turned(const polygon& p, double angle) {
  polygon out;
  for (const point& v : p)
    out.push_back({std::cos(angle) * v.x() - std::sin(angle) * v.y(),
                   std::sin(angle) * v.x() + std::cos(angle) * v.y()});
  return out;
}

// The grid and the remembered witnesses change nothing: the same pieces, vertex for
// vertex, on stars, on axis-aligned bars and combs (collinear vertices that share a
// coordinate), and on the same turned (collinear only up to rounding), where both
// searches see the same exact turns.
TEST(geometry, convex_pieces_equal_the_quadratic_search) {
  std::mt19937_64 rng(4206);
  std::vector<polygon> cases;
  for (int n = 0; n < 300; ++n) {
    const polygon star = random_star(rng, uniform(rng, -3, 3), uniform(rng, -3, 3), 0.2, 5,
                                     uniform_int(rng, 4, n < 250 ? 40 : 300));
    if (geo::polygon_problem(star).empty()) cases.push_back(any_orientation(rng, star));
  }
  for (int n = 0; n < 100; ++n) {
    const polygon h = histogram(rng, uniform_int(rng, 2, n < 80 ? 20 : 200));
    cases.push_back(any_orientation(rng, h));
  }
  for (int teeth = 1; teeth <= 120; teeth += 7) {
    const polygon c = comb(1, 9, 1, 1.1, 1.02, teeth);
    cases.push_back(any_orientation(rng, c));
    polygon quarter; // turned by 90 degrees exactly
    for (const point& v : c) quarter.push_back({-v.y(), v.x()});
    cases.push_back(any_orientation(rng, quarter));
  }
  for (int n = 0; n < 60; ++n) {
    const polygon shape = n % 2 ? histogram(rng, uniform_int(rng, 2, 60))
                                : comb(1, 9, 1, 1.1, 1.02, uniform_int(rng, 1, 40));
    polygon p = turned(shape, uniform(rng, 0, 2 * pi));
    if (n % 3 == 0)
      for (point& v : p) v += point(1e6, -1e6);
    if (geo::polygon_problem(p).empty()) cases.push_back(any_orientation(rng, p));
  }
  std::size_t split = 0;
  for (std::size_t k = 0; k < cases.size(); ++k) {
    ASSERT_EQ(geo::polygon_problem(cases[k]), "") << "case " << k;
    const std::vector<polygon> fast = geo::convex_pieces(cases[k]),
                               reference = quadratic_convex_pieces(cases[k]);
    ASSERT_EQ(fast.size(), reference.size()) << "case " << k;
    for (std::size_t i = 0; i < fast.size(); ++i)
      ASSERT_TRUE(fast[i] == reference[i]) << "case " << k << ", piece " << i;
    split += fast.size() > 1;
  }
  EXPECT_GT(split, cases.size() * 9 / 10);
}

// The 10000-vertex comb of a scenario file's largest polygon: every piece convex, with
// the polygon's vertices, and a point inside the comb exactly when inside a piece; the
// areas add up to the comb's, so no two pieces overlap (testing every pair, as
// check_partition does, would take longer than the decomposition by far).
TEST(geometry, convex_pieces_partition_a_10000_vertex_comb) {
  std::mt19937_64 rng(4207);
  for (const polygon& p : {comb(1, 9, 1, 1.1, 1.02, 2500),
                           any_orientation(rng, turned(comb(-0.4, 0.4, -0.005, 0.005, -0.003, 2500),
                                                       uniform(rng, 0, 2 * pi)))}) {
    ASSERT_EQ(p.size(), 10000u);
    ASSERT_EQ(geo::polygon_problem(p), "");
    const std::vector<polygon> pieces = geo::convex_pieces(p);
    const auto by_xy = [](point a, point b) {
      return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
    };
    polygon sorted = p;
    std::sort(sorted.begin(), sorted.end(), by_xy);
    // 2499 gaps, each splitting the base once more: at least a piece per tooth.
    EXPECT_GE(pieces.size(), 2500u);
    EXPECT_LE(pieces.size(), 2 * 4998u + 1);
    std::vector<std::pair<point, point>> boxes;
    double area = 0;
    for (const polygon& piece : pieces) {
      ASSERT_TRUE(geo::is_convex(piece));
      ASSERT_GT(geo::signed_area(piece), 0);
      area += geo::signed_area(piece);
      point lo = piece[0], hi = piece[0];
      for (const point& v : piece) {
        lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
        ASSERT_TRUE(std::binary_search(sorted.begin(), sorted.end(), v, by_xy))
            << "pieces use the polygon's vertices";
      }
      boxes.emplace_back(lo, hi);
    }
    const double whole = std::abs(geo::signed_area(p));
    EXPECT_NEAR(area, whole, 1e-9 * whole);
    point plo = p[0], phi = p[0];
    for (const point& v : p) plo = plo.cwiseMin(v), phi = phi.cwiseMax(v);
    const double scale = (phi - plo).norm();
    int in = 0;
    for (int m = 0; m < 300; ++m) {
      // Half of them about a random piece: a thin turned comb fills little of its box.
      point lo = plo, hi = phi;
      if (m % 2) {
        const auto& [blo, bhi] = boxes[static_cast<std::size_t>(
            uniform_int(rng, 0, static_cast<int>(pieces.size()) - 1))];
        lo = blo - (bhi - blo), hi = bhi + (bhi - blo);
      }
      const point q{uniform(rng, lo.x(), hi.x()), uniform(rng, lo.y(), hi.y())};
      if (boundary_distance(p, q) < 1e-9 * scale) continue;
      bool in_some = false;
      for (std::size_t k = 0; k < pieces.size() && !in_some; ++k)
        in_some = boxes[k].first.x() <= q.x() && q.x() <= boxes[k].second.x() &&
                  boxes[k].first.y() <= q.y() && q.y() <= boxes[k].second.y() &&
                  geo::contains(pieces[k], q);
      ASSERT_EQ(geo::contains(p, q), in_some) << q.transpose();
      in += in_some;
    }
    EXPECT_GT(in, 20); // 28 inside the turned comb: it fills little of the boxes
  }
}

// A staircase of `steps` steps of random whole widths and heights, from (0, 0) right,
// then up and left step by step.
polygon staircase(std::mt19937_64& rng, int steps) {
  std::vector<double> widths, heights;
  double w = 0;
  for (int k = 0; k < steps; ++k) {
    widths.push_back(uniform_int(rng, 1, 3));
    heights.push_back(uniform_int(rng, 1, 3));
    w += widths.back();
  }
  polygon v{{0, 0}, {w, 0}};
  double x = w, y = 0;
  for (int k = 0; k < steps; ++k) {
    y += heights[static_cast<std::size_t>(k)];
    v.push_back({x, y});
    x -= widths[static_cast<std::size_t>(k)];
    if (x > 0) v.push_back({x, y});
  }
  v.push_back({0, y});
  return v;
}

// A comb on the base y in [0, 1] with teeth and gaps of random whole widths, teeth of
// random heights and gaps of random depths.
polygon random_comb(std::mt19937_64& rng, int teeth) {
  std::vector<point> top; // right to left
  double x = 0;
  for (int t = 0; t < teeth; ++t) {
    const double tooth = uniform_int(rng, 1, 2), top_y = uniform_int(rng, 3, 8);
    top.push_back({x, top_y});
    top.push_back({x + tooth, top_y});
    x += tooth;
    if (t + 1 < teeth) {
      const double gap_y = uniform_int(rng, 1, 2);
      top.push_back({x, gap_y});
      x += uniform_int(rng, 1, 2);
      top.push_back({x, gap_y});
    }
  }
  polygon v{{0, 0}, {x, 0}};
  v.insert(v.end(), top.rbegin(), top.rend());
  return v;
}

std::vector<point> bounding_box(const polygon& p) {
  point lo = p[0], hi = p[0];
  for (const point& v : p) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  return {lo, hi};
}

// Convex pieces, both counter-clockwise: their interiors are disjoint exactly when an
// edge line of one has the whole other piece on its closed outer side (for convex
// polygons a separating line can always be one of their edge lines).
bool exactly_disjoint_interiors(const polygon& a, const polygon& b) {
  const auto separates = [](const polygon& p, const polygon& q) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::all_of(q.begin(), q.end(), [&](point v) {
            return geo::orientation(p[i], p[(i + 1) % p.size()], v) <= 0;
          }))
        return true;
    return false;
  };
  return separates(a, b) || separates(b, a);
}

// check_partition with the exact predicate: every piece convex by exact turns, with the
// polygon's vertices, pairwise disjoint interiors by the exact separating-edge test, the
// areas adding up, and a sampled point (not on a boundary) in exactly one piece iff in
// the polygon. Returns false (with failures added) when the partition is wrong.
bool check_exact_partition(std::mt19937_64& rng, const polygon& p, const std::string& what) {
  std::vector<polygon> pieces;
  try {
    pieces = geo::convex_pieces(p);
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": " << e.what();
    return false;
  }
  bool good = !pieces.empty();
  const auto fail = [&](const std::string& why) {
    if (good) ADD_FAILURE() << what << ": " << why; // the first problem only
    good = false;
  };
  const double orientation = geo::signed_area(p) > 0 ? 1 : -1;
  std::size_t reflex = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    reflex += orientation *
                  geo::orientation(p[(i + p.size() - 1) % p.size()], p[i], p[(i + 1) % p.size()]) <
              0;
  if (pieces.size() > 2 * reflex + 1) fail("more than 2 r + 1 pieces");
  double area = 0;
  std::vector<std::vector<point>> boxes;
  for (std::size_t k = 0; k < pieces.size(); ++k) {
    const polygon& piece = pieces[k];
    if (piece.size() < 3 || !geo::is_convex(piece) || !(geo::signed_area(piece) > 0))
      fail("piece " + std::to_string(k) + " is not convex counter-clockwise");
    for (std::size_t i = 0; i < piece.size(); ++i) {
      if (geo::orientation(piece[(i + piece.size() - 1) % piece.size()], piece[i],
                           piece[(i + 1) % piece.size()]) < 0)
        fail("piece " + std::to_string(k) + " turns right at vertex " + std::to_string(i));
      if (std::none_of(p.begin(), p.end(), [&](point v) { return v == piece[i]; }))
        fail("piece " + std::to_string(k) + " has a vertex not of the polygon");
    }
    area += geo::signed_area(piece);
    boxes.push_back(bounding_box(piece));
  }
  const double whole = std::abs(geo::signed_area(p));
  if (!(std::abs(area - whole) <= 1e-9 * whole))
    fail("pieces' areas add up to " + std::to_string(area) + ", not " + std::to_string(whole));
  for (std::size_t a = 0; a < pieces.size(); ++a)
    for (std::size_t b = a + 1; b < pieces.size(); ++b) {
      if (boxes[a][1].x() <= boxes[b][0].x() || boxes[b][1].x() <= boxes[a][0].x() ||
          boxes[a][1].y() <= boxes[b][0].y() || boxes[b][1].y() <= boxes[a][0].y())
        continue;
      if (!exactly_disjoint_interiors(pieces[a], pieces[b]))
        fail("pieces " + std::to_string(a) + " and " + std::to_string(b) + " overlap");
    }
  const std::vector<point> box = bounding_box(p);
  const double extent = (box[1] - box[0]).norm(),
               near = 1e-9 * extent + 1e-12 * box[0].cwiseAbs().cwiseMax(box[1].cwiseAbs()).norm();
  for (int m = 0; m < 100; ++m) {
    const point q{uniform(rng, box[0].x(), box[1].x()), uniform(rng, box[0].y(), box[1].y())};
    if (boundary_distance(p, q) < near) continue;
    int in = 0;
    bool on_a_piece = false;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (q.x() < boxes[k][0].x() || q.x() > boxes[k][1].x() || q.y() < boxes[k][0].y() ||
          q.y() > boxes[k][1].y())
        continue;
      on_a_piece = on_a_piece || boundary_distance(pieces[k], q) < near;
      in += geo::contains(pieces[k], q);
    }
    if (!on_a_piece && in != (geo::contains(p, q) ? 1 : 0))
      fail("a point in " + std::to_string(in) + " pieces");
  }
  return good;
}

// Rectilinear polygons turned by angles that are not multiples of 90 degrees (and by
// 1e-9), near the origin and 1e6 away: their collinear vertices are collinear only up to
// rounding, where a rounded cross product gives answers that do not fit together.
TEST(geometry, convex_pieces_partition_turned_rectilinear_polygons) {
  std::mt19937_64 rng(4209);
  std::vector<std::pair<std::string, polygon>> shapes;
  for (int n = 0; n < 8; ++n) {
    shapes.emplace_back("bars " + std::to_string(n), histogram(rng, uniform_int(rng, 3, 24)));
    shapes.emplace_back("comb " + std::to_string(n), random_comb(rng, uniform_int(rng, 2, 12)));
    shapes.emplace_back("stairs " + std::to_string(n), staircase(rng, uniform_int(rng, 2, 16)));
  }
  std::vector<double> angles{pi / 6, pi / 4, pi / 3, 2 * pi / 3, 1e-9, -1e-9, pi / 2 + 1e-9,
                             0.1,    1,      2,      3,          4,    5,     6};
  for (int n = 0; n < 6; ++n) angles.push_back(uniform(rng, 0, 2 * pi));
  int cases = 0, failed = 0;
  for (const auto& [name, shape] : shapes) {
    ASSERT_EQ(geo::polygon_problem(shape), "") << name;
    for (double angle : angles)
      for (const point& offset : {point(0, 0), point(1e6, -1e6), point(-3.3e6, 1.7e5)}) {
        polygon p = turned(shape, angle);
        for (point& v : p) v += offset;
        if (!geo::polygon_problem(p).empty()) continue; // not simple once rounded
        ++cases;
        std::ostringstream what;
        what << name << " turned by " << angle << " about (" << offset.x() << ", " << offset.y()
             << ")";
        failed += !check_exact_partition(rng, any_orientation(rng, p), what.str());
      }
  }
  EXPECT_EQ(failed, 0) << "of " << cases;
  EXPECT_GT(cases, 1400);
}

// ---- Rasterisation against the exact checker --------------------------------------------

struct scene {
  geo::workspace ws;
  polygon robot;
  geo::cspace_grid grid;
};

// A random workspace: convex and star-shaped obstacles, a grid reaching a little past the
// border on every side, at coordinates that fall on nothing in particular.
scene random_scene(std::mt19937_64& rng, std::int64_t ntheta) {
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

TEST(geometry, rasterise_matches_the_exact_checker) {
  std::mt19937_64 rng(4206);
  for (std::int64_t ntheta : {1, 6}) {
    for (int n = 0; n < 6; ++n) {
      const scene s = random_scene(rng, ntheta);
      const std::int64_t blocked = expect_matches_checker(s);
      const std::int64_t cells = s.grid.nx * s.grid.ny * s.grid.ntheta;
      // Border and obstacles both present, but far from everything blocked.
      EXPECT_GT(blocked, cells / 3);
      EXPECT_LT(blocked, cells * 9 / 10);
    }
  }
}

TEST(geometry, rasterise_matches_the_exact_checker_for_a_non_convex_robot) {
  std::mt19937_64 rng(4207);
  scene s = random_scene(rng, 6);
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
TEST(geometry, clearance_is_the_distance_to_the_nearest_obstacle_or_border) {
  std::mt19937_64 rng(4208);
  int touching = 0, capped = 0, measured = 0;
  for (int n = 0; n < 6; ++n) {
    scene s = random_scene(rng, 1);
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
TEST(geometry, rasterise_matches_the_exact_checker_for_turned_rectilinear_shapes) {
  std::mt19937_64 rng(4210);
  scene s = random_scene(rng, 6);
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

TEST(geometry, rasterise_counts_touching_on_an_aligned_grid) {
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

TEST(geometry, rasterise_thesis_case_three) {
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

TEST(geometry, protective_layer_in_the_plane) {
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

TEST(geometry, protective_layer_at_the_grid_edge_does_not_wrap) {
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

TEST(geometry, protective_layer_in_three_dimensions_wraps_theta) {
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

TEST(geometry, protective_layer_checks_the_size) {
  grid_cells c(3, 3, 2);
  c.occ.pop_back();
  EXPECT_THROW(geo::add_protective_layer(c.occ, c.g, 1), std::invalid_argument);
}

} // namespace

namespace {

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

} // namespace

TEST(geometry, protective_layer_equals_its_definition_on_random_grids) {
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
