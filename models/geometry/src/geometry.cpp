// Polygons, C-obstacles and the rasterised C-space of sections 4.2 and 4.6.1.
//
// Exact predicates (intersects, covered_by, validity) come from Boost.Geometry, which
// sees our `polygon` (std::vector<point>) directly as an open counter-clockwise ring, so
// a polygon that is already counter-clockwise is never copied. Functions that take
// polygons of either orientation reverse a copy when needed.
//
// Convex decomposition is an ear-clipping triangulation followed by the Hertel–Mehlhorn
// merge of triangles across diagonals. We chose that over CGAL's partitions because our
// polygons are small (tens of vertices), the C-obstacle of a union is exact whatever the
// pieces are (so optimality buys nothing but a few c_obstacle calls), and it keeps the
// library to Boost headers: no GMP/MPFR and no CGAL compile times on a shared machine.
#include "wenn/geometry/geometry.hpp"

#include "detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace wenn::geometry {
namespace {

namespace bg = boost::geometry;
using detail::bounds;
using detail::bounds_of;
using detail::counter_clockwise;
using detail::cross;
using detail::require_valid;

double dot(const point& a, const point& b) {
  return a.dot(b);
}
// Positive when a, b, c turn left.
double turn(point a, point b, point c) {
  return cross(b - a, c - b);
}

std::size_t next_index(std::size_t i, std::size_t n) {
  return i + 1 == n ? 0 : i + 1;
}
std::size_t prev_index(std::size_t i, std::size_t n) {
  return i == 0 ? n - 1 : i - 1;
}

// Consecutive repeated vertices (and a closing repeat of the first) removed.
polygon without_duplicates(const polygon& p) {
  polygon out;
  out.reserve(p.size());
  for (const point& v : p)
    if (out.empty() || !(out.back() == v)) out.push_back(v);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

// Vertices where the boundary goes straight on removed (the shape is unchanged);
// repeated until none is left, since removing one can straighten its neighbour.
polygon without_straight_vertices(polygon p) {
  std::size_t i = 0, unchanged = 0;
  while (p.size() >= 3 && unchanged < p.size()) {
    const std::size_t n = p.size();
    i %= n;
    const point a = p[prev_index(i, n)], b = p[i], c = p[next_index(i, n)];
    if (turn(a, b, c) == 0 && dot(b - a, c - b) >= 0) {
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      unchanged = 0; // slot i now holds the next vertex; the previous one is seen again
    } else {
      ++i;
      ++unchanged;
    }
  }
  return p;
}

// Counter-clockwise, no duplicates, no straight vertices: what the algorithms below
// assume.
polygon normalised(const polygon& p) {
  return without_straight_vertices(counter_clockwise(without_duplicates(p)));
}

// ---- Convex decomposition -------------------------------------------------------------

bool in_closed_triangle(point q, point a, point b, point c) {
  return turn(a, b, q) >= 0 && turn(b, c, q) >= 0 && turn(c, a, q) >= 0;
}

struct triangulation {
  std::vector<std::vector<std::size_t>> pieces; // vertex indices, counter-clockwise
  std::vector<std::pair<std::size_t, std::size_t>> diagonals;
};

// Ear clipping of a normalised simple polygon. An ear is a convex vertex whose triangle
// holds no other remaining vertex (closed, so a diagonal may not graze a vertex either).
// Clipping can leave a vertex on the straight line between its new neighbours; such a
// vertex adds nothing to the remaining polygon and is dropped without a triangle.
triangulation ear_clip(const polygon& p) {
  triangulation out;
  std::vector<std::size_t> ring(p.size());
  for (std::size_t i = 0; i < ring.size(); ++i) ring[i] = i;
  std::size_t start = 0; // resume the search near the last ear: fewer rescans
  while (ring.size() > 3) {
    const std::size_t n = ring.size();
    std::size_t chosen = n;
    bool straight = false;
    double best_turn = 0;
    std::size_t best = n;
    for (std::size_t step = 0; step < n && chosen == n; ++step) {
      const std::size_t t = (start + step) % n;
      const point a = p[ring[prev_index(t, n)]], b = p[ring[t]], c = p[ring[next_index(t, n)]];
      const double tb = turn(a, b, c);
      if (tb == 0 && dot(b - a, c - b) > 0) {
        chosen = t;
        straight = true;
        break;
      }
      if (tb <= 0) continue;
      if (tb > best_turn) best_turn = tb, best = t;
      bool empty = true;
      for (std::size_t u = 0; u < n && empty; ++u) {
        if (u == t || u == prev_index(t, n) || u == next_index(t, n)) continue;
        if (in_closed_triangle(p[ring[u]], a, b, c)) empty = false;
      }
      if (empty) chosen = t;
    }
    // A simple polygon always has an ear; only rounding on a near-degenerate polygon can
    // hide all of them. Clipping the sharpest convex vertex then keeps us going.
    if (chosen == n) chosen = best;
    if (chosen == n) throw std::invalid_argument("convex_pieces: polygon has no convex vertex");
    const std::size_t a = ring[prev_index(chosen, n)], b = ring[chosen],
                      c = ring[next_index(chosen, n)];
    if (!straight) {
      out.pieces.push_back({a, b, c});
      out.diagonals.emplace_back(a, c);
    }
    ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(chosen));
    start = chosen == 0 ? 0 : chosen - 1;
  }
  if (turn(p[ring[0]], p[ring[1]], p[ring[2]]) > 0) out.pieces.push_back(ring);
  return out;
}

// Position of the directed edge a -> b in piece `v`, or v.size() when absent.
std::size_t find_edge(const std::vector<std::size_t>& v, std::size_t a, std::size_t b) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (v[i] == a && v[next_index(i, v.size())] == b) return i;
  return v.size();
}

// Hertel–Mehlhorn: drop every diagonal whose removal leaves both of its ends convex.
// The result has at most four times the minimum number of convex pieces.
std::vector<std::vector<std::size_t>> merge_pieces(const polygon& p, triangulation t) {
  auto& pieces = t.pieces;
  std::vector<bool> alive(pieces.size(), true);
  for (const auto& [a, b] : t.diagonals) {
    std::size_t pi = pieces.size(), qi = pieces.size(), pe = 0, qe = 0;
    for (std::size_t k = 0; k < pieces.size(); ++k) {
      if (!alive[k]) continue;
      const std::size_t e1 = find_edge(pieces[k], a, b);
      if (e1 < pieces[k].size()) pi = k, pe = e1;
      const std::size_t e2 = find_edge(pieces[k], b, a);
      if (e2 < pieces[k].size()) qi = k, qe = e2;
    }
    if (pi == pieces.size() || qi == pieces.size() || pi == qi) continue;
    // The piece on the left of a -> b runs ... a b ..., the one on the right ... b a ...;
    // merged: b (rest of left) a (rest of right).
    const auto& left = pieces[pi];
    const auto& right = pieces[qi];
    std::vector<std::size_t> merged;
    merged.reserve(left.size() + right.size() - 2);
    for (std::size_t k = 0; k < left.size(); ++k)
      merged.push_back(left[(pe + 1 + k) % left.size()]);
    for (std::size_t k = 0; k + 2 < right.size(); ++k)
      merged.push_back(right[(qe + 2 + k) % right.size()]);
    const std::size_t m = merged.size(), at_a = left.size() - 1;
    auto convex_at = [&](std::size_t i) {
      return turn(p[merged[prev_index(i, m)]], p[merged[i]], p[merged[next_index(i, m)]]) >= 0;
    };
    if (!convex_at(0) || !convex_at(at_a)) continue;
    pieces[pi] = std::move(merged);
    alive[qi] = false;
  }
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    if (alive[k]) out.push_back(std::move(pieces[k]));
  return out;
}

} // namespace

namespace detail {

polygon counter_clockwise(polygon p) {
  if (signed_area(p) < 0) std::reverse(p.begin(), p.end());
  return p;
}

void require_valid(const polygon& p, const char* what) {
  const std::string problem = polygon_problem(p);
  if (problem.empty()) return;
  std::string message = what;
  message += ": ";
  message += problem;
  throw std::invalid_argument(message);
}

} // namespace detail

// ---- Basics ---------------------------------------------------------------------------

// Section 4.6.1: the configuration (x, y, theta) puts the reference point at (x, y) and
// turns the robot by theta about it.
Eigen::Isometry2d placement(double x, double y, double theta) {
  Eigen::Isometry2d m = Eigen::Isometry2d::Identity();
  m.translate(point(x, y)).rotate(Eigen::Rotation2Dd(theta));
  return m;
}

polygon place(const polygon& local, double x, double y, double theta) {
  const Eigen::Isometry2d m = placement(x, y, theta);
  polygon out;
  out.reserve(local.size());
  for (const point& p : local) out.push_back(m * p);
  return out;
}

double reach(const polygon& local) {
  double r = 0;
  for (const point& p : local) r = std::max(r, p.norm());
  return r;
}

double signed_area(const polygon& p) {
  // Relative to the first vertex: less cancellation far from the origin.
  double twice = 0;
  for (std::size_t i = 1; i + 1 < p.size(); ++i) twice += cross(p[i] - p[0], p[i + 1] - p[0]);
  return 0.5 * twice;
}

// Convex: every turn goes the same way (straight vertices allowed, reversals not) and the
// boundary winds around once, which rules out stars such as the pentagram.
bool is_convex(const polygon& p) {
  const polygon q = without_duplicates(p);
  const std::size_t n = q.size();
  if (n < 3) return false;
  int sign = 0;
  double winding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const point e1 = q[i] - q[prev_index(i, n)], e2 = q[next_index(i, n)] - q[i];
    const double t = cross(e1, e2);
    if (t == 0 && dot(e1, e2) < 0) return false;
    const int s = (t > 0) - (t < 0);
    if (s != 0) {
      if (sign != 0 && s != sign) return false;
      sign = s;
    }
    winding += std::atan2(t, dot(e1, e2));
  }
  // The winding is a multiple of 2 pi; anything but +-1 turns is a star or degenerate.
  return sign != 0 && std::abs(std::abs(winding) - 2 * std::numbers::pi) < 1.0;
}

// Andrew's monotone chain.
polygon convex_hull(std::vector<point> pts) {
  std::sort(pts.begin(), pts.end(),
            [](point a, point b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  pts.erase(std::unique(pts.begin(), pts.end(), [](point a, point b) { return a == b; }),
            pts.end());
  if (pts.size() < 3) return pts;
  polygon hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) { // lower chain
    while (k >= 2 && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) { // upper chain
    while (k >= lower && turn(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1); // the last point repeats the first
  return hull;
}

std::string polygon_problem(const polygon& p) {
  for (const point& v : p)
    if (!std::isfinite(v.x()) || !std::isfinite(v.y())) return "a vertex is not a finite number";
  const polygon q = counter_clockwise(without_duplicates(p));
  if (q.size() < 3) return "fewer than 3 distinct vertices";
  std::string message;
  if (!bg::is_valid(q, message)) return message;
  if (!(signed_area(q) > 0)) return "zero area";
  return {};
}

std::vector<polygon> convex_pieces(const polygon& p) {
  require_valid(p, "convex_pieces");
  if (is_convex(p)) return {counter_clockwise(p)};
  const polygon q = normalised(p);
  std::vector<polygon> out;
  for (const auto& piece : merge_pieces(q, ear_clip(q))) {
    polygon v;
    v.reserve(piece.size());
    for (std::size_t i : piece) v.push_back(q[i]);
    out.push_back(without_straight_vertices(std::move(v)));
  }
  return out;
}

// ---- C-obstacles (section 4.2) --------------------------------------------------------

// obstacle ⊕ (−R(theta)·robot): the reference point q touches the obstacle iff
// q + R·r = o for some robot point r and obstacle point o. Its boundary is traced by the
// robot sliding around the obstacle in contact. Both boundaries are walked
// counter-clockwise from their lowest (then leftmost) vertex, whose sum is the lowest
// vertex of the C-obstacle, taking at each step the edge of smaller direction angle.
polygon c_obstacle(const polygon& robot_local, double theta, const polygon& obstacle) {
  if (!is_convex(robot_local)) throw std::invalid_argument("c_obstacle: robot is not convex");
  if (!is_convex(obstacle)) throw std::invalid_argument("c_obstacle: obstacle is not convex");
  const Eigen::Rotation2Dd turn_by(theta);
  polygon reflected;
  reflected.reserve(robot_local.size());
  for (const point& r : robot_local) reflected.push_back(-(turn_by * r));
  const polygon obs = normalised(obstacle), rob = normalised(reflected);
  auto lowest = [](const polygon& v) {
    return static_cast<std::size_t>(std::min_element(v.begin(), v.end(),
                                                     [](point a, point b) {
                                                       return a.y() < b.y() ||
                                                              (a.y() == b.y() && a.x() < b.x());
                                                     }) -
                                    v.begin());
  };
  const std::size_t n = obs.size(), m = rob.size(), obs_start = lowest(obs),
                    rob_start = lowest(rob);
  auto obs_at = [&](std::size_t i) { return obs[(obs_start + i) % n]; };
  auto rob_at = [&](std::size_t j) { return rob[(rob_start + j) % m]; };
  polygon out;
  out.reserve(n + m);
  std::size_t i = 0, j = 0;
  // Edge angles rise from [0, pi) to below 2 pi on both walks, and the two current edges
  // are always less than pi apart, so the sign of their cross product orders them.
  while (i < n || j < m) {
    out.push_back(obs_at(i) + rob_at(j));
    if (i == n) {
      ++j;
      continue;
    }
    if (j == m) {
      ++i;
      continue;
    }
    const double order = cross(obs_at(i + 1) - obs_at(i), rob_at(j + 1) - rob_at(j));
    // Type B contact: a robot vertex slides along this obstacle edge.
    if (order >= 0) ++i;
    // Type A contact: this robot edge slides over an obstacle vertex. (Parallel edges,
    // order == 0, are both at once: the robot edge lies flush on the obstacle edge.)
    if (order <= 0) ++j;
  }
  return without_straight_vertices(without_duplicates(out));
}

// The Minkowski sum of two convex polygons is the hull of their vertex sums. The hull,
// rather than the contact walk of c_obstacle, since C-obstacles of thin pieces come
// out with turns that rounding has made slightly concave; the hull of their points
// still holds them.
polygon grown_by_square(const polygon& convex, double half_side) {
  if (!(half_side >= 0)) throw std::invalid_argument("grown_by_square: negative half side");
  std::vector<point> sums;
  sums.reserve(4 * convex.size());
  for (const point& v : convex)
    for (const point& corner : {point(-1, -1), point(1, -1), point(1, 1), point(-1, 1)})
      sums.push_back(v + half_side * corner);
  return convex_hull(std::move(sums));
}

// ---- Predicates -----------------------------------------------------------------------

double distance(const polygon& a, const polygon& b) {
  const auto pa = counter_clockwise(a), pb = counter_clockwise(b);
  // bg::distance measures between boundaries; one polygon inside the other is overlap.
  return bg::intersects(pa, pb) ? 0.0 : bg::distance(pa, pb);
}

bool intersects(const polygon& a, const polygon& b) {
  return bg::intersects(counter_clockwise(a), counter_clockwise(b));
}

bool contains(const polygon& p, point q) {
  return bg::covered_by(q, counter_clockwise(p));
}

// ---- The exact checker ----------------------------------------------------------------

// Stored counter-clockwise so Boost sees them as rings without copies. The robot keeps
// all its vertices (only reversed, never thinned): rasterise's border test takes the
// extremes over the same vertices and must agree bit for bit.
exact_collision_checker::exact_collision_checker(workspace ws, polygon robot_local)
    : ws_(std::move(ws)), robot_(std::move(robot_local)) {
  require_valid(robot_, "exact_collision_checker: robot");
  for (const polygon& o : ws_.obstacles) require_valid(o, "exact_collision_checker: obstacle");
  robot_ = counter_clockwise(robot_);
  for (polygon& o : ws_.obstacles) {
    o = counter_clockwise(o);
    const bounds b = bounds_of(o);
    obstacle_bounds_.push_back({b.xmin, b.xmax, b.ymin, b.ymax});
  }
}

bool exact_collision_checker::in_collision(double x, double y, double theta) const {
  const polygon placed = place(robot_, x, y, theta);
  // The border is an obstacle (section 5.1.2, the workspace bounds): the robot must lie strictly
  // inside the rectangle. The rectangle is convex, so checking the vertices is exact.
  const bounds r = bounds_of(placed);
  if (r.xmin <= ws_.xmin || r.xmax >= ws_.xmax || r.ymin <= ws_.ymin || r.ymax >= ws_.ymax)
    return true;
  for (std::size_t k = 0; k < ws_.obstacles.size(); ++k) {
    const auto& o = obstacle_bounds_[k];
    // Disjoint boxes (strictly) mean disjoint polygons: skip Boost.
    if (r.xmax < o[0] || r.xmin > o[1] || r.ymax < o[2] || r.ymin > o[3]) continue;
    if (bg::intersects(placed, ws_.obstacles[k])) return true;
  }
  return false;
}

} // namespace wenn::geometry
