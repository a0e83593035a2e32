// The convex decomposition of a simple polygon (geometry::convex_pieces), which
// C-obstacles of non-convex shapes are built from (section 4.2).
//
// Convex decomposition is an ear-clipping triangulation followed by the Hertel–Mehlhorn
// merge of triangles across diagonals. We chose that over CGAL's partitions because our
// polygons are small (tens of vertices), the C-obstacle of a union is exact whatever the
// pieces are (so optimality buys nothing but a few c_obstacle calls), and it keeps the
// library to Boost headers: no GMP/MPFR and no CGAL compile times on a shared machine.
// Every turn it decides by is the exact orientation() (orientation.hpp), so that its
// decisions fit together also where vertices are collinear only up to rounding, as on a
// turned rectilinear polygon.
#include "wenn/geometry/geometry.hpp"

#include "detail.hpp"
#include "wenn/geometry/orientation.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <utility>
#include <vector>

namespace wenn::geometry {
namespace {

using detail::bounds;
using detail::bounds_of;
using detail::dot;
using detail::next_index;
using detail::prev_index;
using detail::turn;

// The closed triangle a b c (counter-clockwise), for testing many points of its
// bounding box. The same answers as orientation(a, b, q) >= 0 && orientation(b, c, q) >=
// 0 && orientation(c, a, q) >= 0, but each edge's rounded turn is held against one error
// bound that covers every point of the box (worked out as in orientation.hpp, with
// |q - corner| at most the box's extent), computed once: the ear search makes tens of
// millions of these tests on a 10000-vertex comb.
class closed_triangle {
public:
  closed_triangle(point a, point b, point c)
      : corner_{a, b, c}, lo_(a.cwiseMin(b).cwiseMin(c)), hi_(a.cwiseMax(b).cwiseMax(c)) {
    const point extent = hi_ - lo_;
    for (int i = 0; i < 3; ++i) {
      edge_[i] = corner_[(i + 1) % 3] - corner_[i];
      bound_[i] =
          0x1p-50 * (std::abs(edge_[i].x()) * extent.y() + std::abs(edge_[i].y()) * extent.x());
      if (!(bound_[i] >= 0x1p-900)) bound_[i] = INFINITY; // underflow: always exactly
    }
  }
  const point& lo() const { return lo_; }
  const point& hi() const { return hi_; }
  bool in_box(point q) const {
    return lo_.x() <= q.x() && q.x() <= hi_.x() && lo_.y() <= q.y() && q.y() <= hi_.y();
  }
  // q must be in the box. The exact turns only once no edge has q clearly outside: a
  // vertex in line with one edge of a turned comb's triangle is most often well outside
  // another.
  bool holds(point q) const {
    bool doubt[3];
    for (int i = 0; i < 3; ++i) {
      const point d = q - corner_[i];
      const double det = edge_[i].x() * d.y() - edge_[i].y() * d.x();
      if (det < -bound_[i]) return false;
      doubt[i] = !(det > bound_[i]);
    }
    for (int i = 0; i < 3; ++i)
      if (doubt[i] && orientation(corner_[i], corner_[(i + 1) % 3], q) < 0) return false;
    return true;
  }

private:
  point corner_[3], lo_, hi_, edge_[3];
  double bound_[3];
};

struct triangulation {
  std::vector<std::vector<std::size_t>> pieces; // vertex indices, counter-clockwise
  std::vector<std::pair<std::size_t, std::size_t>> diagonals;
};

// Ear clipping of a simple polygon without exactly straight vertices, counter-clockwise.
// An ear is a strictly convex vertex whose triangle holds no other remaining vertex
// (closed, so a diagonal may not graze a vertex either). Clipping can leave a vertex on
// the straight line between its new neighbours; such a vertex adds nothing to the
// remaining polygon and is dropped without a triangle. With exact turns, the remaining
// polygon stays simple and always has an ear (a leaf triangle of any triangulation
// passes the closed test).
//
// The search takes, from near the last ear on, the first vertex that is an ear. Two
// things keep that from being quadratic on polygons of thousands of vertices without
// changing which ear it takes: the remaining vertices are looked up in a grid of
// buckets, so a triangle is tested only against the vertices near it; and a vertex
// found not to be an ear remembers the vertex inside its triangle, which it still holds
// until one of the two changes (its neighbour is clipped, or that vertex is).
triangulation ear_clip(const polygon& p) {
  triangulation out;
  const std::size_t total = p.size();
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::vector<std::size_t> next(total), prev(total), witness(total, none);
  std::vector<char> alive(total, 1);
  for (std::size_t i = 0; i < total; ++i)
    next[i] = next_index(i, total), prev[i] = prev_index(i, total);

  // Buckets of about one vertex each over the bounding box, near square.
  const bounds box = bounds_of(p);
  const double w = box.xmax - box.xmin, h = box.ymax - box.ymin;
  const double side = std::max(std::sqrt(w * h / static_cast<double>(total)),
                               std::max(w, h) / static_cast<double>(total));
  const auto cells_along = [&](double extent) {
    return static_cast<std::size_t>(
        std::clamp(std::ceil(extent / side), 1.0, static_cast<double>(total)));
  };
  const std::size_t gx = cells_along(w), gy = cells_along(h);
  const auto column = [&](double x) {
    return static_cast<std::size_t>(
        std::clamp(std::floor((x - box.xmin) / side), 0.0, static_cast<double>(gx - 1)));
  };
  const auto row = [&](double y) {
    return static_cast<std::size_t>(
        std::clamp(std::floor((y - box.ymin) / side), 0.0, static_cast<double>(gy - 1)));
  };
  std::vector<std::size_t> first(gx * gy + 1, 0), members(total);
  for (const point& v : p) ++first[row(v.y()) * gx + column(v.x()) + 1];
  for (std::size_t k = 1; k < first.size(); ++k) first[k] += first[k - 1];
  {
    std::vector<std::size_t> fill(first.begin(), first.end() - 1);
    for (std::size_t i = 0; i < total; ++i)
      members[fill[row(p[i].y()) * gx + column(p[i].x())]++] = i;
  }
  // A vertex in the closed triangle lies in the triangle's box, and column and row are
  // monotone (each rounded step is), so it is in a bucket between those of the box's
  // corners: the grid sees every vertex the full scan would find.
  // A remaining vertex other than a, b, c in the closed triangle a b c, or none.
  const auto inside = [&](std::size_t a, std::size_t b, std::size_t c) {
    const closed_triangle triangle(p[a], p[b], p[c]);
    const std::size_t x0 = column(triangle.lo().x()), x1 = column(triangle.hi().x()),
                      y0 = row(triangle.lo().y()), y1 = row(triangle.hi().y());
    for (std::size_t y = y0; y <= y1; ++y)
      for (std::size_t k = first[y * gx + x0]; k < first[y * gx + x1 + 1]; ++k) {
        const std::size_t u = members[k];
        if (!alive[u] || u == a || u == b || u == c || !triangle.in_box(p[u])) continue;
        if (triangle.holds(p[u])) return u;
      }
    return none;
  };

  std::size_t n = total;
  std::size_t start = 0; // resume the search near the last ear: fewer rescans
  while (n > 3) {
    std::size_t chosen = none;
    bool straight = false;
    std::size_t first_convex = none;
    std::size_t t = start;
    for (std::size_t step = 0; step < n; ++step, t = next[t]) {
      const std::size_t ia = prev[t], ic = next[t];
      const point a = p[ia], b = p[t], c = p[ic];
      const int tb = orientation(a, b, c);
      if (tb == 0 && dot(b - a, c - b) > 0) {
        chosen = t;
        straight = true;
        break;
      }
      if (tb <= 0) continue;
      if (first_convex == none) first_convex = t;
      if (witness[t] != none && alive[witness[t]]) continue;
      witness[t] = inside(ia, t, ic);
      if (witness[t] == none) {
        chosen = t;
        break;
      }
    }
    // Not on a polygon that is simple in exact arithmetic. Boost's validity check has
    // tolerances of its own, so an input may pass it and still touch itself by a
    // rounding error; clipping a convex vertex then keeps us going.
    if (chosen == none) chosen = first_convex;
    if (chosen == none) throw std::invalid_argument("convex_pieces: polygon has no convex vertex");
    const std::size_t a = prev[chosen], c = next[chosen];
    if (!straight) {
      out.pieces.push_back({a, chosen, c});
      out.diagonals.emplace_back(a, c);
    }
    // The search goes on from the vertex before the ear, or from the one after it when
    // the ear was the first of the remaining vertices in index order.
    start = a > chosen ? c : a;
    next[a] = c, prev[c] = a;
    alive[chosen] = 0;
    witness[a] = witness[c] = none; // their triangles change
    --n;
  }
  std::size_t lowest = start;
  for (std::size_t k = 0, v = start; k < 3; ++k, v = next[v]) lowest = std::min(lowest, v);
  const std::vector<std::size_t> last{lowest, next[lowest], next[next[lowest]]};
  if (orientation(p[last[0]], p[last[1]], p[last[2]]) > 0) out.pieces.push_back(last);
  return out;
}

// Hertel–Mehlhorn: drop every diagonal whose removal leaves both of its ends convex.
// The result has at most four times the minimum number of convex pieces. Pieces are
// rings of corners (a vertex and the corners before and after it in its piece), so a
// merge splices two rings in constant time, and a directed edge finds the corner it
// starts from: a polygon of thousands of vertices merges into a large piece in linear
// time. A merged piece starts at b, as in the tests' quadratic reference, whose pieces
// these must equal vertex for vertex.
std::vector<std::vector<std::size_t>> merge_pieces(const polygon& p, triangulation t) {
  struct corner {
    std::size_t vertex, next, prev, piece;
  };
  std::vector<corner> corners;
  std::vector<std::size_t> head(t.pieces.size()); // the corner each piece starts at
  const auto key = [](std::size_t a, std::size_t b) {
    return static_cast<std::uint64_t>(a) << 32 | static_cast<std::uint64_t>(b);
  };
  std::unordered_map<std::uint64_t, std::size_t> from; // directed edge -> its first corner
  from.reserve(3 * t.pieces.size());
  for (std::size_t k = 0; k < t.pieces.size(); ++k) {
    const auto& v = t.pieces[k];
    const std::size_t c0 = corners.size(), m = v.size();
    head[k] = c0;
    for (std::size_t i = 0; i < m; ++i) {
      corners.push_back({v[i], c0 + next_index(i, m), c0 + prev_index(i, m), k});
      from[key(v[i], v[next_index(i, m)])] = c0 + i;
    }
  }
  // Union-find: the piece a triangle went into.
  std::vector<std::size_t> into(t.pieces.size());
  for (std::size_t k = 0; k < into.size(); ++k) into[k] = k;
  const auto piece_of = [&](std::size_t k) {
    while (into[k] != k) k = into[k] = into[into[k]];
    return k;
  };
  std::vector<bool> alive(t.pieces.size(), true);
  const auto at = [&](std::size_t c) { return p[corners[c].vertex]; };
  for (const auto& [a, b] : t.diagonals) {
    const auto l = from.find(key(a, b)), r = from.find(key(b, a));
    if (l == from.end() || r == from.end()) continue;
    // left: ... la lb ...; right: ... rb ra ... (the edges still there, not spliced away)
    const std::size_t la = l->second, rb = r->second;
    const std::size_t lb = corners[la].next, ra = corners[rb].next;
    if (corners[lb].vertex != b || corners[ra].vertex != a) continue;
    const std::size_t pi = piece_of(corners[la].piece), qi = piece_of(corners[rb].piece);
    if (pi == qi) continue;
    // Merged: b (rest of left) a (rest of right); convex at a and at b?
    if (orientation(at(corners[la].prev), p[a], at(corners[ra].next)) < 0 ||
        orientation(at(corners[rb].prev), p[b], at(corners[lb].next)) < 0)
      continue;
    const std::size_t after_a = corners[ra].next, before_b = corners[rb].prev;
    corners[la].next = after_a, corners[after_a].prev = la;
    corners[before_b].next = lb, corners[lb].prev = before_b;
    head[pi] = lb;
    alive[qi] = false;
    into[qi] = pi;
  }
  std::vector<std::vector<std::size_t>> out;
  for (std::size_t k = 0; k < t.pieces.size(); ++k) {
    if (!alive[k]) continue;
    std::vector<std::size_t>& v = out.emplace_back();
    std::size_t c = head[k];
    do {
      v.push_back(corners[c].vertex);
      c = corners[c].next;
    } while (c != head[k]);
  }
  return out;
}

} // namespace

std::vector<polygon> convex_pieces(const polygon& p) {
  detail::require_valid(p, "convex_pieces");
  if (is_convex(p)) return {detail::counter_clockwise(p)};
  const polygon q = detail::without_exactly_straight_vertices(
      detail::counter_clockwise(detail::without_duplicates(p)));
  std::vector<polygon> out;
  for (const auto& piece : merge_pieces(q, ear_clip(q))) {
    polygon v;
    v.reserve(piece.size());
    for (std::size_t i : piece) v.push_back(q[i]);
    out.push_back(detail::without_exactly_straight_vertices(std::move(v)));
  }
  return out;
}

} // namespace wenn::geometry
