// Tests for geometry::convex_pieces: the pieces partition the polygon (convex, with its
// vertices, disjoint interiors, the same union) on star-shaped, rectilinear and turned
// rectilinear polygons and on a 10000-vertex comb, and equal the quadratic reference
// search of geometry_harness.hpp piece for piece. Random cases use fixed seeds.
#include "geometry_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace geometry_harness;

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

} // namespace
