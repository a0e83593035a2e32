#include "shapes.hpp"

#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

namespace wenn::scenario::detail {
namespace {

// Tolerance of the rectangle's right angles: |cos| of each corner's angle.
constexpr double right_angle_tolerance = 1e-9;
// Cross products this small relative to the edge lengths count as collinear, so that
// near-degenerate shapes are rejected rather than judged by rounding noise.
constexpr double collinear_tolerance = 1e-12;

double cross(vec2 a, vec2 b) {
  return a.x * b.y - a.y * b.x;
}
double dot(vec2 a, vec2 b) {
  return a.x * b.x + a.y * b.y;
}
vec2 minus(vec2 a, vec2 b) {
  return {a.x - b.x, a.y - b.y};
}

// Sign of the turn p -> q -> r, 0 when collinear within collinear_tolerance.
int orientation(vec2 p, vec2 q, vec2 r) {
  const vec2 a = minus(q, p), b = minus(r, p);
  const double c = cross(a, b);
  if (std::abs(c) <= collinear_tolerance * std::hypot(a.x, a.y) * std::hypot(b.x, b.y)) return 0;
  return c > 0 ? 1 : -1;
}

// q on segment [p, r], given that the three are collinear.
bool within(vec2 p, vec2 q, vec2 r) {
  return std::min(p.x, r.x) <= q.x && q.x <= std::max(p.x, r.x) && std::min(p.y, r.y) <= q.y &&
         q.y <= std::max(p.y, r.y);
}

// Closed segments [a, b] and [c, d] share a point (touching counts).
bool segments_meet(vec2 a, vec2 b, vec2 c, vec2 d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && within(a, c, b)) || (o2 == 0 && within(a, d, b)) ||
         (o3 == 0 && within(c, a, d)) || (o4 == 0 && within(c, b, d));
}

std::string vertex_name(const std::vector<vertex_at>& vs, std::size_t i) {
  return cat("vertex ", std::to_string(i + 1), " (line ", std::to_string(vs[i].line), ")");
}

std::string edge_name(const std::vector<vertex_at>& vs, std::size_t i) {
  const std::size_t j = (i + 1) % vs.size();
  return cat("edge ", std::to_string(i + 1), "-", std::to_string(j + 1), " (lines ",
             std::to_string(vs[i].line), "-", std::to_string(vs[j].line), ")");
}

// The first pair of edges (i < j, not neighbours) that meet, in the order of i then j,
// if any. Two edges can meet only where their closed bounding boxes overlap (a crossing
// point, or an end on the other edge, lies in both), so a sweep over x in the order of
// the edges' left ends tests just those pairs: a 10000-vertex comb has a few per edge,
// where testing all N^2 / 2 pairs took most of a minute.
std::optional<std::pair<std::size_t, std::size_t>>
first_meeting_edges(const std::vector<vertex_at>& vs) {
  const std::size_t n = vs.size();
  auto at = [&](std::size_t i) { return vs[i % n].v; };
  struct box {
    double x0, x1, y0, y1;
    std::size_t edge;
  };
  std::vector<box> boxes;
  boxes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const vec2 a = at(i), b = at(i + 1);
    boxes.push_back(
        {std::min(a.x, b.x), std::max(a.x, b.x), std::min(a.y, b.y), std::max(a.y, b.y), i});
  }
  std::sort(boxes.begin(), boxes.end(), [](const box& a, const box& b) { return a.x0 < b.x0; });
  std::optional<std::pair<std::size_t, std::size_t>> first;
  std::vector<box> open; // the boxes reaching as far right as the current one's left end
  for (const box& e : boxes) {
    std::erase_if(open, [&](const box& o) { return o.x1 < e.x0; });
    for (const box& o : open) {
      if (o.y1 < e.y0 || e.y1 < o.y0) continue;
      const std::size_t i = std::min(o.edge, e.edge), j = std::max(o.edge, e.edge);
      if (j < i + 2 || (i == 0 && j == n - 1)) continue; // neighbours share a vertex
      if (first && std::pair(i, j) >= *first) continue;
      if (segments_meet(at(i), at(i + 1), at(j), at(j + 1))) first = std::pair(i, j);
    }
    open.push_back(e);
  }
  return first;
}

} // namespace

std::string simplicity_problem(const std::vector<vertex_at>& vs) {
  const std::size_t n = vs.size();
  auto at = [&](std::size_t i) { return vs[i % n].v; };
  for (std::size_t i = 0; i < n; ++i) {
    if (at(i).x == at(i + 1).x && at(i).y == at(i + 1).y) {
      return cat(vertex_name(vs, i), " and ", vertex_name(vs, (i + 1) % n),
                 " being the same point");
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    // Neighbouring edges at vertex i+1 overlap when they run back along each other.
    const vec2 corner = at(i + 1), a = minus(at(i), corner), b = minus(at(i + 2), corner);
    if (orientation(corner, at(i), at(i + 2)) == 0 && dot(a, b) > 0) {
      return cat(edge_name(vs, i), " and ", edge_name(vs, (i + 1) % n), " overlapping");
    }
  }
  if (const auto meet = first_meeting_edges(vs))
    return cat(edge_name(vs, meet->first), " and ", edge_name(vs, meet->second), " meeting");
  double area2 = 0, extent = 0;
  for (std::size_t i = 0; i < n; ++i) {
    area2 += cross(at(i), at(i + 1));
    extent = std::max({extent, std::abs(at(i).x - at(0).x), std::abs(at(i).y - at(0).y)});
  }
  if (std::abs(area2) <= collinear_tolerance * extent * extent) return "zero area";
  return {};
}

std::string rectangle_problem(const std::vector<vertex_at>& vs) {
  for (std::size_t i = 0; i < 4; ++i) {
    const vec2 a = minus(vs[(i + 3) % 4].v, vs[i].v), b = minus(vs[(i + 1) % 4].v, vs[i].v);
    const double la = std::hypot(a.x, a.y), lb = std::hypot(b.x, b.y);
    if (la == 0 || lb == 0) return cat(vertex_name(vs, i), " repeating its neighbour");
    const double cosine = dot(a, b) / (la * lb);
    if (std::abs(cosine) > right_angle_tolerance) {
      const double degrees = std::acos(std::clamp(cosine, -1.0, 1.0)) * 180.0 / std::numbers::pi;
      return cat("an angle of ", number_text(degrees), " degrees at ", vertex_name(vs, i));
    }
  }
  return {};
}

} // namespace wenn::scenario::detail
