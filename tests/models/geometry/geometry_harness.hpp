#pragma once
// What the geometry tests share: random and rectilinear polygon generators, polygon
// comparisons, and the quadratic convex decomposition the fast one must equal piece for
// piece. Random generators take the test's own fixed-seed engine.
#include "wenn/geometry/geometry.hpp"
#include "wenn/geometry/orientation.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

namespace geometry_harness {

namespace geo = wenn::geometry;
using geo::point;
using geo::polygon;
inline constexpr double pi = std::numbers::pi;

inline double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}
inline int uniform_int(std::mt19937_64& rng, int lo, int hi) {
  return std::uniform_int_distribution<int>(lo, hi)(rng);
}

inline double turn(point a, point b, point c) {
  return (b.x() - a.x()) * (c.y() - b.y()) - (b.y() - a.y()) * (c.x() - b.x());
}

inline polygon reversed(polygon p) {
  std::reverse(p.begin(), p.end());
  return p;
}

// Randomly one orientation or the other: every function must accept both.
inline polygon any_orientation(std::mt19937_64& rng, polygon p) {
  return uniform_int(rng, 0, 1) ? reversed(std::move(p)) : p;
}

// Convex hull of random points in a disc: a random convex polygon.
inline polygon random_convex(std::mt19937_64& rng, double cx, double cy, double r) {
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
inline polygon random_star(std::mt19937_64& rng, double cx, double cy, double rmin, double rmax,
                           int n) {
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
inline polygon rectangle(double w, double h, double ox = 0, double oy = 0) {
  return {{-w / 2 - ox, -h / 2 - oy},
          {w / 2 - ox, -h / 2 - oy},
          {w / 2 - ox, h / 2 - oy},
          {-w / 2 - ox, h / 2 - oy}};
}

// Same vertex cycle within tol, after making both counter-clockwise and starting b at
// the vertex nearest to a's first.
inline bool same_polygon(polygon a, polygon b, double tol) {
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

inline double segment_distance(point q, point a, point b) {
  const double dx = b.x() - a.x(), dy = b.y() - a.y();
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((q.x() - a.x()) * dx + (q.y() - a.y()) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(q.x() - (a.x() + t * dx), q.y() - (a.y() + t * dy));
}

inline double boundary_distance(const polygon& p, point q) {
  double d = INFINITY;
  for (std::size_t i = 0; i < p.size(); ++i)
    d = std::min(d, segment_distance(q, p[i], p[(i + 1) % p.size()]));
  return d;
}

// Counter-clockwise, every turn strictly left: no repeated or collinear vertex.
inline void expect_strictly_convex_ccw(const polygon& p) {
  ASSERT_GE(p.size(), 3u);
  EXPECT_GT(geo::signed_area(p), 0);
  for (std::size_t i = 0; i < p.size(); ++i)
    EXPECT_GT(turn(p[(i + p.size() - 1) % p.size()], p[i], p[(i + 1) % p.size()]), 0)
        << "vertex " << i;
}

// The decomposition without the bucket grid and the remembered witnesses (every
// remaining vertex tested against every candidate ear, every piece searched for each
// diagonal): the reference that the fast one must equal piece for piece, same ears and
// same merges. Its turns are the library's exact ones: it checks the search, not the
// predicate.
inline std::vector<polygon> quadratic_convex_pieces(const polygon& input) {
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
inline polygon comb(double x0, double x1, double y0, double ytop, double ygap, int teeth) {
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
inline polygon histogram(std::mt19937_64& rng, int bars) {
  polygon v{{0, 0}, {static_cast<double>(bars), 0}};
  for (int b = bars - 1; b >= 0; --b) {
    const double h = uniform_int(rng, 1, 6);
    v.push_back({b + 1.0, h});
    v.push_back({static_cast<double>(b), h});
  }
  return v;
}

inline polygon turned(const polygon& p, double angle) {
  polygon out;
  for (const point& v : p)
    out.push_back({std::cos(angle) * v.x() - std::sin(angle) * v.y(),
                   std::sin(angle) * v.x() + std::cos(angle) * v.y()});
  return out;
}

// A staircase of `steps` steps of random whole widths and heights, from (0, 0) right,
// then up and left step by step.
inline polygon staircase(std::mt19937_64& rng, int steps) {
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
inline polygon random_comb(std::mt19937_64& rng, int teeth) {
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

} // namespace geometry_harness
