// The exact side of orientation(): the determinant as a sum of products of
// coordinates, each product split exactly into two doubles (fma), summed into an
// expansion (a list of doubles whose exact sum is the value and whose bits do not
// overlap), whose largest part then has the sign of the whole. The method is
// Shewchuk's ("Adaptive Precision Floating-Point Arithmetic and Fast Robust Geometric
// Predicates", 1997), written here for one determinant without his adaptive stages:
// it only runs when the filter in orientation.hpp is in doubt.
#include "wenn/geometry/orientation.hpp"

#include <cmath>
#include <cstddef>

namespace wenn::geometry::detail {
namespace {

// hi + lo == a + b exactly, hi the rounded sum (Knuth's two-sum: no ordering needed).
void two_sum(double a, double b, double& hi, double& lo) {
  hi = a + b;
  const double b_virtual = hi - a;
  const double a_virtual = hi - b_virtual;
  lo = (a - a_virtual) + (b - b_virtual);
}

// An exact sum of doubles, as nonoverlapping parts.
struct expansion {
  double part[12];
  std::size_t size = 0;

  // Shewchuk's grow-expansion: the new term absorbs each part in turn, the rounding
  // errors left behind are the new parts (zeros dropped), nonoverlapping again.
  void add(double x) {
    std::size_t kept = 0;
    for (std::size_t i = 0; i < size; ++i) {
      double lo;
      two_sum(x, part[i], x, lo);
      if (lo != 0) part[kept++] = lo;
    }
    if (x != 0) part[kept++] = x;
    size = kept;
  }
  void add_product(double a, double b) {
    const double hi = a * b;
    add(std::fma(a, b, -hi)); // the product's rounding error, exact
    add(hi);
  }
  // Nonoverlapping parts: the largest in magnitude outweighs all the others together.
  int sign() const {
    double largest = 0;
    for (std::size_t i = 0; i < size; ++i)
      if (std::abs(part[i]) > std::abs(largest)) largest = part[i];
    return (largest > 0) - (largest < 0);
  }
};

} // namespace

int orientation_exact(const point& a, const point& b, const point& c) {
  // (b - a) x (c - a) = a x b + b x c + c x a: no rounded differences.
  expansion e;
  e.add_product(a.x(), b.y());
  e.add_product(-a.y(), b.x());
  e.add_product(b.x(), c.y());
  e.add_product(-b.y(), c.x());
  e.add_product(c.x(), a.y());
  e.add_product(-c.y(), a.x());
  return e.sign();
}

} // namespace wenn::geometry::detail
