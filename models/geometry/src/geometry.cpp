// Polygons, C-obstacles, the predicates and the exact collision checker of sections 4.2
// and 4.6.1; the convex decomposition is in convex_pieces.cpp, the raster in cspace.cpp.
//
// Exact predicates (intersects, covered_by, validity) come from Boost.Geometry, which
// sees our `polygon` (std::vector<point>) directly as an open counter-clockwise ring, so
// a polygon that is already counter-clockwise is never copied. Functions that take
// polygons of either orientation reverse a copy when needed.
#include "wenn/geometry/geometry.hpp"

#include "detail.hpp"
#include "wenn/geometry/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <span>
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
using detail::dot;
using detail::next_index;
using detail::prev_index;
using detail::require_valid;
using detail::turn;
using detail::without_duplicates;

// The boundary goes straight on at b (or b repeats a or c), by the rounded turn: for
// the C-obstacle walk, whose results are only ever grown by a slack.
bool straight_when_rounded(point a, point b, point c) {
  return turn(a, b, c) == 0 && dot(b - a, c - b) >= 0;
}
// The same exactly, for the decomposition. Once a, b, c are exactly collinear, b - a and
// c - b are parallel and their rounded coordinates keep their signs, so the sign of the
// rounded dot product is exact too.
bool exactly_straight(point a, point b, point c) {
  return orientation(a, b, c) == 0 && dot(b - a, c - b) >= 0;
}

// Vertices where the boundary goes straight on removed (the shape is unchanged);
// repeated until none is left, since removing one can straighten its neighbour.
template <class Straight>
polygon without_straight_vertices(polygon p, Straight straight) {
  std::size_t i = 0, unchanged = 0;
  while (p.size() >= 3 && unchanged < p.size()) {
    const std::size_t n = p.size();
    i %= n;
    const point a = p[prev_index(i, n)], b = p[i], c = p[next_index(i, n)];
    if (straight(a, b, c)) {
      p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
      unchanged = 0; // slot i now holds the next vertex; the previous one is seen again
    } else {
      ++i;
      ++unchanged;
    }
  }
  return p;
}

polygon without_straight_vertices(polygon p) {
  return without_straight_vertices(std::move(p), straight_when_rounded);
}

// Counter-clockwise, no duplicates, no straight vertices: what the C-obstacle walk
// assumes (the decomposition removes the exactly straight ones instead).
polygon normalised(const polygon& p) {
  return without_straight_vertices(counter_clockwise(without_duplicates(p)));
}

} // namespace

namespace detail {

polygon without_duplicates(const polygon& p) {
  polygon out;
  out.reserve(p.size());
  for (const point& v : p)
    if (out.empty() || !(out.back() == v)) out.push_back(v);
  while (out.size() > 1 && out.front() == out.back()) out.pop_back();
  return out;
}

polygon without_exactly_straight_vertices(polygon p) {
  return without_straight_vertices(std::move(p), exactly_straight);
}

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
// boundary winds around once, which rules out stars such as the pentagram. The turns are
// exact (convex_pieces returns a polygon that passes as it is); the winding only needs
// to tell one whole turn from none or two.
bool is_convex(const polygon& p) {
  const polygon q = without_duplicates(p);
  const std::size_t n = q.size();
  if (n < 3) return false;
  int sign = 0;
  double winding = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const point e1 = q[i] - q[prev_index(i, n)], e2 = q[next_index(i, n)] - q[i];
    const int s = orientation(q[prev_index(i, n)], q[i], q[next_index(i, n)]);
    if (s == 0 && dot(e1, e2) < 0) return false; // exactly collinear: the sign is exact
    if (s != 0) {
      if (sign != 0 && s != sign) return false;
      sign = s;
    }
    // The turn's size from the rounded vectors, its side from the exact sign: at the
    // sharp ends of a sliver, a rounded cross product of the wrong sign would count
    // -pi where the turn is +pi.
    winding += s * std::atan2(std::abs(cross(e1, e2)), dot(e1, e2));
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

namespace {

// Distance from q to the segment [a, b].
double to_segment(const point& q, const point& a, const point& b) {
  const point d = b - a;
  const double l2 = d.squaredNorm();
  const double t = l2 > 0 ? std::clamp((q - a).dot(d) / l2, 0.0, 1.0) : 0.0;
  return (q - (a + t * d)).norm();
}

// The distance between two convex counter-clockwise polygons a and b, capped at `cap`;
// 0 when they touch or overlap. an and bn hold each edge's outward unit normal (edge i
// from vertex i to i + 1; zero for an edge of no length). Two convex polygons are
// disjoint exactly when an edge normal of one separates them (separating axes); then
// their nearest points include a vertex of one on an edge of the other. The largest
// separation along a normal is a lower bound on the distance, so one of at least `cap`
// ends the test.
double convex_distance(std::span<const point> a, std::span<const point> an,
                       std::span<const point> b, std::span<const point> bn, double cap) {
  bool separated = false;
  for (int side = 0; side < 2; ++side) {
    const auto p = side == 0 ? a : b, o = side == 0 ? b : a;
    const auto pn = side == 0 ? an : bn;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (pn[i].x() == 0 && pn[i].y() == 0) continue;
      double lowest = std::numeric_limits<double>::infinity();
      for (const point& v : o) lowest = std::min(lowest, pn[i].dot(v - p[i]));
      if (lowest >= cap) return cap;
      if (lowest > 0) separated = true;
    }
  }
  if (!separated) return 0;
  double d = cap;
  for (int side = 0; side < 2; ++side) {
    const auto p = side == 0 ? a : b, o = side == 0 ? b : a;
    for (const point& v : o)
      for (std::size_t i = 0, n = p.size(); i < n; ++i)
        d = std::min(d, to_segment(v, p[i], p[next_index(i, n)]));
  }
  return d;
}

// Outward unit normals of a counter-clockwise polygon's edges (zero for an edge of no
// length).
std::vector<point> edge_normals(const polygon& p) {
  std::vector<point> n;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const point e = p[next_index(i, p.size())] - p[i];
    const double len = e.norm();
    n.push_back(len > 0 ? point(e.y() / len, -e.x() / len) : point(0, 0));
  }
  return n;
}

} // namespace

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
    for (polygon& piece : convex_pieces(o)) {
      const bounds pb = bounds_of(piece);
      piece_bounds_.push_back({pb.xmin, pb.xmax, pb.ymin, pb.ymax});
      obstacle_normals_.push_back(edge_normals(piece));
      obstacle_pieces_.push_back(std::move(piece));
    }
  }
  for (const polygon& piece : convex_pieces(robot_)) {
    const auto normals = edge_normals(piece);
    robot_vertices_.insert(robot_vertices_.end(), piece.begin(), piece.end());
    robot_normals_.insert(robot_normals_.end(), normals.begin(), normals.end());
    robot_ends_.push_back(robot_vertices_.size());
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

double exact_collision_checker::clearance(double x, double y, double theta, double cap) const {
  const Eigen::Isometry2d m = placement(x, y, theta);
  // The robot's pieces placed, their normals turned with them: on the stack when small.
  const std::size_t n = robot_vertices_.size();
  std::array<point, 64> small_v, small_n;
  std::vector<point> big_v, big_n;
  if (n > small_v.size()) {
    big_v.resize(n);
    big_n.resize(n);
  }
  const std::span<point> v =
      n > small_v.size() ? std::span<point>(big_v) : std::span<point>(small_v.data(), n);
  const std::span<point> nv =
      n > small_n.size() ? std::span<point>(big_n) : std::span<point>(small_n.data(), n);
  const Eigen::Matrix2d turn = m.linear();
  constexpr double inf = std::numeric_limits<double>::infinity();
  bounds r{inf, -inf, inf, -inf};
  for (std::size_t i = 0; i < n; ++i) {
    v[i] = m * robot_vertices_[i];
    nv[i] = turn * robot_normals_[i];
    r.xmin = std::min(r.xmin, v[i].x());
    r.xmax = std::max(r.xmax, v[i].x());
    r.ymin = std::min(r.ymin, v[i].y());
    r.ymax = std::max(r.ymax, v[i].y());
  }
  // The border: the rectangle is convex, so the vertices come closest to its sides.
  double c =
      std::min({cap, r.xmin - ws_.xmin, ws_.xmax - r.xmax, r.ymin - ws_.ymin, ws_.ymax - r.ymax});
  if (!(c > 0)) return 0;
  for (std::size_t k = 0; k < obstacle_pieces_.size(); ++k) {
    const auto& o = piece_bounds_[k];
    // The boxes' distance is a lower bound on the polygons': skip a piece that cannot
    // lower c.
    const double dx = std::max({0.0, o[0] - r.xmax, r.xmin - o[1]});
    const double dy = std::max({0.0, o[2] - r.ymax, r.ymin - o[3]});
    if (dx * dx + dy * dy >= c * c) continue;
    for (std::size_t p = 0, from = 0; p < robot_ends_.size(); from = robot_ends_[p], ++p) {
      const std::size_t len = robot_ends_[p] - from;
      c = std::min(c, convex_distance(v.subspan(from, len), nv.subspan(from, len),
                                      obstacle_pieces_[k], obstacle_normals_[k], c));
      if (!(c > 0)) return 0;
    }
  }
  return c;
}

} // namespace wenn::geometry
