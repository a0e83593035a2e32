// The rasterised C-space (section 4.6.1): the C-obstacles of each orientation drawn into
// a layer of cells, the border, and the protective layer (section 5.1.2).
//
// The box test (cell_test::box) blocks a cell when some configuration of its closed box
// may collide. On x and y that is exact: the robot at theta touches a convex obstacle
// piece from some point of the square of half side h about c iff c lies in the
// C-obstacle grown by that square (a Minkowski sum with a convex box). On theta it is
// conservative: the layer's interval is covered by sub-angles theta_j, each within half
// a sub-step s / 2 of every angle it stands for, and a robot point r turned by at most
// s / 2 moves by the chord 2 |r| sin(s / 4) <= margin. So the robot at theta lies in the
// robot at theta_j grown by a disc of that radius, inside the square of half side
// margin: growing the C-obstacle at theta_j by h + margin covers every angle of the
// interval. The border is exact over the interval: each vertex's extreme x and y over
// an arc are at the arc's ends or where it passes an axis.
#include "wenn/geometry/cspace.hpp"

#include "detail.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace wenn::geometry {
namespace {

namespace bg = boost::geometry;
using detail::bounds;
using detail::bounds_of;

constexpr double two_pi = 2 * std::numbers::pi;

// Cell indices whose centres v0 + i * step may lie in [lo, hi], widened by one cell each
// side so rounding in the division never loses a centre on the boundary. Empty when
// first > last.
std::pair<std::int64_t, std::int64_t> index_range(double lo, double hi, double v0, double step,
                                                  std::int64_t n) {
  const double first = std::max(0.0, std::floor((lo - v0) / step) - 1);
  const double last = std::min(static_cast<double>(n - 1), std::ceil((hi - v0) / step) + 1);
  if (!(first <= last)) return {1, 0};
  return {static_cast<std::int64_t>(first), static_cast<std::int64_t>(last)};
}

// The interval [lo, hi] of y where the vertical line at x meets a convex polygon; empty
// (lo > hi) when it misses. Rounding here is within the box test's relative 1e-9.
std::pair<double, double> column_span(const polygon& convex, double x) {
  double lo = INFINITY, hi = -INFINITY;
  for (std::size_t e = 0; e < convex.size(); ++e) {
    const point& a = convex[e];
    const point& b = convex[e + 1 == convex.size() ? 0 : e + 1];
    if (x < std::min(a.x(), b.x()) || x > std::max(a.x(), b.x())) continue;
    if (a.x() == b.x()) {
      lo = std::min({lo, a.y(), b.y()});
      hi = std::max({hi, a.y(), b.y()});
      continue;
    }
    const double t = std::clamp((x - a.x()) / (b.x() - a.x()), 0.0, 1.0);
    const double y = a.y() + t * (b.y() - a.y());
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  return {lo, hi};
}

// True when the arc of angles [from, from + length] (length < 2 pi) passes `angle`.
bool arc_passes(double from, double length, double angle) {
  double d = std::fmod(angle - from, two_pi);
  if (d < 0) d += two_pi;
  return d <= length;
}

// The robot's extent about its reference point over every theta in [from, from + length].
bounds swept_extent(const polygon& robot, double from, double length) {
  constexpr double quarter = std::numbers::pi / 2;
  bounds ext{INFINITY, -INFINITY, INFINITY, -INFINITY};
  const Eigen::Rotation2Dd first(from), last(from + length);
  for (const point& r : robot) {
    for (const point& v : {point(first * r), point(last * r)}) {
      ext.xmin = std::min(ext.xmin, v.x());
      ext.xmax = std::max(ext.xmax, v.x());
      ext.ymin = std::min(ext.ymin, v.y());
      ext.ymax = std::max(ext.ymax, v.y());
    }
    const double rho = r.norm(), phi = std::atan2(r.y(), r.x());
    if (arc_passes(phi + from, length, 0)) ext.xmax = std::max(ext.xmax, rho);
    if (arc_passes(phi + from, length, quarter)) ext.ymax = std::max(ext.ymax, rho);
    if (arc_passes(phi + from, length, 2 * quarter)) ext.xmin = std::min(ext.xmin, -rho);
    if (arc_passes(phi + from, length, 3 * quarter)) ext.ymin = std::min(ext.ymin, -rho);
  }
  return ext;
}

void check_grid(const cspace_grid& g) {
  if (g.nx < 0 || g.ny < 0 || g.ntheta < 1)
    throw std::invalid_argument("rasterise: grid needs nx, ny >= 0 and ntheta >= 1");
  if (!(g.cell > 0) || !std::isfinite(g.cell) || !std::isfinite(g.x0) || !std::isfinite(g.y0) ||
      !std::isfinite(g.theta0) || !std::isfinite(g.dtheta))
    throw std::invalid_argument("rasterise: grid needs a positive cell and finite origins");
  if (g.ntheta > 1 &&
      !(g.dtheta > 0 && g.dtheta * static_cast<double>(g.ntheta) <= two_pi * 1.000001))
    throw std::invalid_argument("rasterise: ntheta layers need 0 < dtheta <= 2 pi / ntheta");
}

// The thesis's test: the robot at each cell's centre.
void rasterise_centres(const workspace& ws, const polygon& robot_local,
                       const std::vector<polygon>& robot_pieces,
                       const std::vector<polygon>& obstacle_pieces, const cspace_grid& g,
                       std::vector<std::uint8_t>& occ) {
  const auto nx = g.nx, ny = g.ny, nt = g.ntheta;
  for (std::int64_t k = 0; k < nt; ++k) {
    const double theta = g.theta0 + static_cast<double>(k) * g.dtheta;
    // The border: written as x + min_x(R r) <= xmin over the very vertices and rotation
    // that place() uses, so it agrees with the exact checker to the bit.
    const polygon turned = place(robot_local, 0, 0, theta);
    const bounds ext = bounds_of(turned);
    for (std::int64_t i = 0; i < nx; ++i) {
      const double x = g.x0 + static_cast<double>(i) * g.cell;
      const bool out_x = x + ext.xmin <= ws.xmin || x + ext.xmax >= ws.xmax;
      for (std::int64_t j = 0; j < ny; ++j) {
        const double y = g.y0 + static_cast<double>(j) * g.cell;
        if (out_x || y + ext.ymin <= ws.ymin || y + ext.ymax >= ws.ymax) occ[g.index(i, j, k)] = 1;
      }
    }
    for (const polygon& rp : robot_pieces) {
      for (const polygon& op : obstacle_pieces) {
        const polygon cob = c_obstacle(rp, theta, op); // counter-clockwise: a Boost ring
        const bounds b = bounds_of(cob);
        const auto [i0, i1] = index_range(b.xmin, b.xmax, g.x0, g.cell, nx);
        const auto [j0, j1] = index_range(b.ymin, b.ymax, g.y0, g.cell, ny);
        for (std::int64_t i = i0; i <= i1; ++i) {
          for (std::int64_t j = j0; j <= j1; ++j) {
            std::uint8_t& cell = occ[g.index(i, j, k)];
            const point centre(g.x0 + static_cast<double>(i) * g.cell,
                               g.y0 + static_cast<double>(j) * g.cell);
            if (cell == 0 && bg::covered_by(centre, cob)) cell = 1;
          }
        }
      }
    }
  }
}

// The box test: see the top of this file for why it covers the whole box.
void rasterise_boxes(const workspace& ws, const polygon& robot_local,
                     const std::vector<polygon>& robot_pieces,
                     const std::vector<polygon>& obstacle_pieces, const cspace_grid& g,
                     std::vector<std::uint8_t>& occ) {
  const auto nx = g.nx, ny = g.ny, nt = g.ntheta;
  const double h = g.half_cell(), d = g.half_turn();
  // Rounding slack, relative to the largest coordinate in play: computed boundaries
  // may be off by a few ulps, and slack only ever blocks more.
  const double scale =
      std::max({1.0, std::abs(ws.xmin), std::abs(ws.xmax), std::abs(ws.ymin), std::abs(ws.ymax),
                std::abs(g.x0) + g.cell * static_cast<double>(nx),
                std::abs(g.y0) + g.cell * static_cast<double>(ny), reach(robot_local)});
  const double slack = 1e-9 * scale;
  const orientation_cover cover = cover_of(robot_local, g);
  const double sub_step = 2 * d / cover.sub_angles;
  std::vector<double> piece_margin;
  for (const polygon& rp : robot_pieces)
    piece_margin.push_back(2 * reach(rp) * std::sin(sub_step / 4));

  for (std::int64_t k = 0; k < nt; ++k) {
    const double theta_k = g.theta0 + static_cast<double>(k) * g.dtheta;
    // The border, exact over the box: the swept extent over the whole interval, and the
    // square's half side h on top.
    const bounds ext = swept_extent(robot_local, theta_k - d, 2 * d);
    for (std::int64_t i = 0; i < nx; ++i) {
      const double x = g.x0 + static_cast<double>(i) * g.cell;
      const bool out_x = x - h + ext.xmin <= ws.xmin + slack || x + h + ext.xmax >= ws.xmax - slack;
      for (std::int64_t j = 0; j < ny; ++j) {
        const double y = g.y0 + static_cast<double>(j) * g.cell;
        if (out_x || y - h + ext.ymin <= ws.ymin + slack || y + h + ext.ymax >= ws.ymax - slack)
          occ[g.index(i, j, k)] = 1;
      }
    }
    for (int s = 0; s < cover.sub_angles; ++s) {
      const double theta = theta_k - d + (s + 0.5) * sub_step;
      for (std::size_t p = 0; p < robot_pieces.size(); ++p) {
        for (const polygon& op : obstacle_pieces) {
          const polygon grown =
              grown_by_square(c_obstacle(robot_pieces[p], theta, op), h + piece_margin[p] + slack);
          // Convex: fill column by column between the two crossings of its boundary.
          const bounds b = bounds_of(grown);
          const auto [i0, i1] = index_range(b.xmin, b.xmax, g.x0, g.cell, nx);
          for (std::int64_t i = i0; i <= i1; ++i) {
            const auto [ylo, yhi] = column_span(grown, g.x0 + static_cast<double>(i) * g.cell);
            if (!(ylo <= yhi)) continue;
            const double jlo = std::max(0.0, std::ceil((ylo - g.y0) / g.cell));
            const double jhi =
                std::min(static_cast<double>(ny - 1), std::floor((yhi - g.y0) / g.cell));
            for (auto j = static_cast<std::int64_t>(jlo); j <= static_cast<std::int64_t>(jhi); ++j)
              occ[g.index(i, j, k)] = 1;
          }
        }
      }
    }
  }
}

} // namespace

orientation_cover cover_of(const polygon& robot_local, const cspace_grid& g) {
  const double d = g.half_turn(), rho = reach(robot_local);
  if (d == 0 || rho == 0) return {1, 0};
  // Enough sub-angles that the margin stays under a sixteenth of a cell: small against
  // the half cell every box adds anyway. Capped for robots huge against the cell.
  const double target = g.cell / 16;
  const double step = 4 * std::asin(std::min(1.0, target / (2 * rho)));
  const int n = static_cast<int>(std::clamp(std::ceil(2 * d / step), 1.0, 1024.0));
  return {n, 2 * rho * std::sin(2 * d / n / 4)};
}

std::vector<std::uint8_t> rasterise(const workspace& ws, const polygon& robot_local,
                                    const cspace_grid& g, cell_test test) {
  check_grid(g);
  detail::require_valid(robot_local, "rasterise: robot");
  std::vector<std::uint8_t> occ(static_cast<std::size_t>(g.nx * g.ny * g.ntheta), 0);
  if (occ.empty()) return occ;

  // The union of piece-by-piece C-obstacles is the C-obstacle of the unions.
  const std::vector<polygon> robot_pieces = convex_pieces(robot_local);
  std::vector<polygon> obstacle_pieces;
  for (const polygon& o : ws.obstacles) {
    detail::require_valid(o, "rasterise: obstacle");
    for (polygon& piece : convex_pieces(o)) obstacle_pieces.push_back(std::move(piece));
  }
  if (test == cell_test::centre)
    rasterise_centres(ws, robot_local, robot_pieces, obstacle_pieces, g, occ);
  else
    rasterise_boxes(ws, robot_local, robot_pieces, obstacle_pieces, g, occ);
  return occ;
}

// ---- Protective layer (sections 4.6.1, 5.1.2) -----------------------------------------

namespace {

// dst[r] |= src[r + shift] for every r where both lie in [from, to).
void or_shifted(std::uint8_t* dst, const std::uint8_t* src, std::size_t from, std::size_t to,
                std::ptrdiff_t shift) {
  const std::size_t n = to - from, s = static_cast<std::size_t>(shift < 0 ? -shift : shift);
  if (s >= n) return;
  if (shift > 0)
    for (std::size_t r = from; r + s < to; ++r) dst[r] |= src[r + s];
  else
    for (std::size_t r = from + s; r < to; ++r) dst[r] |= src[r - s];
}

} // namespace

// One layer is a dilation by the 18 offsets that change one or two coordinates by one:
// the 3 x 3 square in x, y on the same theta layer, and the plus of x, y steps (and no
// step) on the two theta layers next to it. Both come from shifted copies ORed
// together: y then x for the square, theta last, so every pass is a run of byte ORs.
void add_protective_layer(std::vector<std::uint8_t>& occupancy, const cspace_grid& g, int layers) {
  const auto nx = g.nx, ny = g.ny, nt = g.ntheta;
  if (nx < 0 || ny < 0 || nt < 1 || occupancy.size() != static_cast<std::size_t>(nx * ny * nt))
    throw std::invalid_argument("add_protective_layer: occupancy does not match the grid");
  if (layers <= 0 || occupancy.empty()) return;
  const auto sj = static_cast<std::size_t>(nt), si = static_cast<std::size_t>(ny * nt);
  const std::size_t n = occupancy.size();
  std::vector<std::uint8_t> with_y, plus, square;
  for (int layer = 0; layer < layers; ++layer) {
    const std::uint8_t* a = occupancy.data();
    with_y = occupancy; // a and its y neighbours, never across an x column
    for (std::size_t base = 0; base < n; base += si) {
      or_shifted(with_y.data(), a, base, base + si, -static_cast<std::ptrdiff_t>(sj));
      or_shifted(with_y.data(), a, base, base + si, static_cast<std::ptrdiff_t>(sj));
    }
    plus = with_y; // a, its y and its x neighbours
    or_shifted(plus.data(), a, 0, n, -static_cast<std::ptrdiff_t>(si));
    or_shifted(plus.data(), a, 0, n, static_cast<std::ptrdiff_t>(si));
    square = with_y; // the 3 x 3 square
    or_shifted(square.data(), with_y.data(), 0, n, -static_cast<std::ptrdiff_t>(si));
    or_shifted(square.data(), with_y.data(), 0, n, static_cast<std::ptrdiff_t>(si));
    if (nt > 1) // the plus on the theta layers either side, theta periodic
      for (std::size_t row = 0; row < n; row += sj) {
        std::uint8_t* out = square.data() + row;
        const std::uint8_t* in = plus.data() + row;
        out[0] |= in[1 % sj] | in[sj - 1];
        for (std::size_t k = 1; k + 1 < sj; ++k) out[k] |= in[k - 1] | in[k + 1];
        out[sj - 1] |= in[sj - 2] | in[0];
      }
    // A pass that blocks nothing leaves the next one nothing to grow from either.
    const bool grew = square != occupancy;
    occupancy.swap(square);
    if (!grew) return;
  }
}

} // namespace wenn::geometry
