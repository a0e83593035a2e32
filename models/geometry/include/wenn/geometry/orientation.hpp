#pragma once
// The sign of a turn, exact for double coordinates: the one predicate the convex
// decomposition decides by (docs/RELIABILITY.md, "Convex decomposition"). A rounded
// cross product can call three points left, straight and right depending on which of
// them comes first; decisions made with it do not fit together on points that are
// collinear only up to rounding (a turned rectilinear polygon).
//
// Filtered: the cross product in double decides whenever it is larger than its rounding
// error can be; otherwise (nearly or exactly collinear points) the determinant is summed
// exactly from the products of the coordinates (src/orientation.cpp).
#include "wenn/geometry/geometry.hpp"

#include <cmath>

namespace wenn::geometry {

namespace detail {
/// The exact sign of (b - a) x (c - a), for when the rounded one is in doubt.
int orientation_exact(const point& a, const point& b, const point& c);
} // namespace detail

/// +1 when a, b, c turn left (counter-clockwise), -1 when they turn right, 0 when they
/// lie exactly on one line; the same answer for any order of the arguments (negated for
/// an odd permutation). Exact for every coordinate that is 0 or of magnitude between
/// 1e-140 and 1e150, where products of two coordinates neither underflow nor overflow
/// (scenario files bound them by 1e9).
inline int orientation(const point& a, const point& b, const point& c) {
  const double l = (b.x() - a.x()) * (c.y() - a.y());
  const double r = (b.y() - a.y()) * (c.x() - a.x());
  const double det = l - r;
  // Each difference and product, and the final subtraction, is off by at most half an
  // ulp: 3 eps (|l| + |r|) + O(eps^2) in all, eps = 2^-53 (also when the compiler fuses
  // a product into the subtraction). 2^-50 is more than twice that. Products that
  // underflowed have absolute errors instead, hence the floor on the sum.
  const double sum = std::abs(l) + std::abs(r);
  if (sum >= 0x1p-900) {
    const double bound = 0x1p-50 * sum;
    if (det > bound) return 1;
    if (det < -bound) return -1;
  }
  // Both products exactly zero (a difference of doubles is zero only when they are
  // equal): the common case of points sharing a coordinate, decided without the sum.
  if ((b.x() == a.x() || c.y() == a.y()) && (b.y() == a.y() || c.x() == a.x())) return 0;
  return detail::orientation_exact(a, b, c);
}

} // namespace wenn::geometry
