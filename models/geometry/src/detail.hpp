#pragma once
// What geometry.cpp, convex_pieces.cpp and cspace.cpp share and nobody else sees: our point
// (Eigen's Vector2d) and polygon as Boost.Geometry types, and the small helpers both use.
#include "wenn/geometry/geometry.hpp"

// Boost 1.74's is_valid trips GCC 12's -Wmaybe-uninitialized inside its rescale policy
// (a false positive in Boost's own code); silenced for Boost's lines only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <boost/geometry.hpp>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <cstddef>

// Eigen::Vector2d as a Boost.Geometry point, and our polygon (std::vector of them) as an
// open counter-clockwise ring, so a polygon that is already counter-clockwise is handed
// to Boost without a copy. Only ever handed to Boost after orienting it.
namespace boost::geometry::traits {
template <>
struct tag<Eigen::Vector2d> {
  using type = point_tag;
};
template <>
struct coordinate_type<Eigen::Vector2d> {
  using type = double;
};
template <>
struct coordinate_system<Eigen::Vector2d> {
  using type = cs::cartesian;
};
template <>
struct dimension<Eigen::Vector2d> : boost::mpl::int_<2> {};
template <std::size_t D>
struct access<Eigen::Vector2d, D> {
  static double get(const Eigen::Vector2d& p) { return p[D]; }
  static void set(Eigen::Vector2d& p, double v) { p[D] = v; }
};
template <>
struct tag<wenn::geometry::polygon> {
  using type = ring_tag;
};
template <>
struct point_order<wenn::geometry::polygon> {
  static const order_selector value = counterclockwise;
};
template <>
struct closure<wenn::geometry::polygon> {
  static const closure_selector value = open;
};
} // namespace boost::geometry::traits

namespace wenn::geometry::detail {

namespace bg = boost::geometry;

inline double cross(const point& a, const point& b) {
  return a.x() * b.y() - a.y() * b.x();
}
inline double dot(const point& a, const point& b) {
  return a.dot(b);
}
/// Positive when a, b, c turn left (rounded: orientation() is the exact sign).
inline double turn(point a, point b, point c) {
  return cross(b - a, c - b);
}

inline std::size_t next_index(std::size_t i, std::size_t n) {
  return i + 1 == n ? 0 : i + 1;
}
inline std::size_t prev_index(std::size_t i, std::size_t n) {
  return i == 0 ? n - 1 : i - 1;
}

struct bounds {
  double xmin, xmax, ymin, ymax;
};

inline bounds bounds_of(const polygon& p) {
  bounds b{p[0].x(), p[0].x(), p[0].y(), p[0].y()};
  for (const point& v : p) {
    b.xmin = std::min(b.xmin, v.x());
    b.xmax = std::max(b.xmax, v.x());
    b.ymin = std::min(b.ymin, v.y());
    b.ymax = std::max(b.ymax, v.y());
  }
  return b;
}

/// Consecutive repeated vertices (and a closing repeat of the first) removed.
polygon without_duplicates(const polygon& p);
/// Vertices where the boundary goes exactly straight on (orientation() 0, no reversal)
/// removed, repeatedly: what the convex decomposition works on.
polygon without_exactly_straight_vertices(polygon p);
/// Counter-clockwise copy (reversed when p winds clockwise).
polygon counter_clockwise(polygon p);
/// Throws std::invalid_argument "what: reason" when p is not a simple polygon.
void require_valid(const polygon& p, const char* what);

} // namespace wenn::geometry::detail
