// The two certifiers of car-like curves: on the C-space's cells and on the exact polygons.
#include "wenn/planning/carlike.hpp"

#include "carlike_search.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace wenn::planning {
using detail::two_pi;
using kinematics::wrap_2pi;

namespace {

// The cells i whose closed box [c0 + i cell - half, c0 + i cell + half] meets [lo, hi],
// widened by a relative 1e-9 so that rounding can only add cells.
std::pair<std::int64_t, std::int64_t> cells_meeting(double lo, double hi, double c0, double cell,
                                                    double half) {
  const double slack = 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi), std::abs(c0)});
  return {static_cast<std::int64_t>(std::ceil((lo - slack - c0 - half) / cell)),
          static_cast<std::int64_t>(std::floor((hi + slack - c0 + half) / cell))};
}

} // namespace

cell_certifier::cell_certifier(const cspace& cs, std::span<const std::uint8_t> occupancy,
                               double radius, double step)
    : certifier(radius), cs_(cs), occ_(occupancy), step_(step) {
  if (!cs.three_d()) throw logic_error("car-like certification needs orientation layers");
  if (occupancy.size() != static_cast<std::size_t>(cs.grid.nx * cs.grid.ny * cs.grid.ntheta))
    throw logic_error("car-like certification on an occupancy of the wrong size");
  if (!(radius > 0 && step > 0 && std::isfinite(radius) && std::isfinite(step)))
    throw logic_error("car-like certification needs a radius and a step > 0");
}

bool cell_certifier::certified(const kinematics::pose& q) const {
  const auto& g = cs_.grid;
  const double x = q.position.x(), y = q.position.y();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(q.theta)) return false;
  const double h = 0.5 * step_;
  const auto [i0, i1] = cells_meeting(x - h, x + h, g.x0, g.cell, g.half_cell());
  const auto [j0, j1] = cells_meeting(y - h, y + h, g.y0, g.cell, g.half_cell());
  if (i0 < 0 || j0 < 0 || i1 >= g.nx || j1 >= g.ny) return false; // off the grid
  // Heading moves at most (ds / 2) / R within half a step of arc length.
  const double t = wrap_2pi(q.theta), w = h / radius();
  auto [k0, k1] = cells_meeting(t - w, t + w, g.theta0, g.dtheta, g.half_turn());
  if (k1 - k0 + 1 >= g.ntheta) {
    k0 = 0;
    k1 = g.ntheta - 1;
  }
  for (std::int64_t i = i0; i <= i1; ++i)
    for (std::int64_t j = j0; j <= j1; ++j)
      for (std::int64_t k = k0; k <= k1; ++k) {
        const std::int64_t kk = ((k % g.ntheta) + g.ntheta) % g.ntheta;
        if (occ_[static_cast<std::size_t>((i * g.ny + j) * g.ntheta + kk)] != 0) return false;
      }
  return true;
}

bool cell_certifier::certified(const kinematics::curve& c) const {
  // The samples of kinematics::sample(c, ds), which cuts every segment into pieces of at
  // most ds: each point of the curve is within ds / 2 of arc length of a sample, hence
  // inside that sample's box. Each is computed as sample() computes it, but only when
  // tested, and coarse to fine (every 32nd, then every 16th between, ...): a curve
  // through an obstacle fails after a few samples wherever the obstacle lies, without
  // the rest being computed. Every sample is tested once.
  const auto segs = c.segments();
  if (segs.empty()) return certified(c.start()) && certified(c.goal());
  std::array<kinematics::pose, 8> knot;
  std::array<double, 8> pieces{};
  std::array<std::size_t, 9> first{};
  double s0 = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    knot[i] = c.at(s0);
    pieces[i] = std::max(1.0, std::ceil(segs[i].length / step_));
    if (pieces[i] > 1e8) throw input_error("expected at most 1e8 samples, got a finer step");
    first[i + 1] = first[i] + static_cast<std::size_t>(pieces[i]);
    s0 += segs[i].length;
  }
  const std::size_t n = first[segs.size()] + 1; // sample 0 is the start
  auto pose_of = [&](std::size_t m) -> kinematics::pose {
    if (m == 0) return c.start();
    if (m + 1 == n) {
      // The goal as asked for, its theta continuing the samples' (as sample()).
      const auto q = kinematics::advance(knot[segs.size() - 1], segs.back().type,
                                         segs.back().direction * segs.back().length, c.radius());
      return {c.goal().position,
              c.goal().theta + std::round((q.theta - c.goal().theta) / two_pi) * two_pi};
    }
    std::size_t seg = 0;
    while (m > first[seg + 1]) ++seg;
    const double k = static_cast<double>(m - first[seg]);
    const double d = k == pieces[seg] ? segs[seg].length : segs[seg].length * k / pieces[seg];
    return kinematics::advance(knot[seg], segs[seg].type, segs[seg].direction * d, c.radius());
  };
  for (std::size_t stride = 32; stride >= 1; stride /= 2)
    for (std::size_t m = 0; m < n; m += stride)
      if ((stride == 32 || m % (2 * stride) != 0) && !certified(pose_of(m))) return false;
  return true;
}

std::string cell_certifier::refusal() const {
  return "a cell its box meets is blocked or off the grid";
}

exact_certifier::exact_certifier(const geometry::exact_collision_checker& exact, double radius,
                                 double clearance)
    : certifier(radius), exact_(exact), clearance_(clearance),
      arc_factor_(1 + geometry::reach(exact.robot()) / radius) {
  if (!(radius > 0 && clearance > 0 && std::isfinite(radius) && std::isfinite(clearance)))
    throw logic_error("exact car-like certification needs a radius and a clearance > 0");
}

double exact_certifier::clearance_at(const kinematics::pose& q, double cap) const {
  const double x = q.position.x(), y = q.position.y();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(q.theta)) return 0;
  return exact_.clearance(x, y, q.theta, cap);
}

bool exact_certifier::certified(const kinematics::pose& q) const {
  return clearance_at(q, clearance_) >= clearance_;
}

std::string exact_certifier::refusal() const {
  char b[96];
  std::snprintf(b, sizeof b, "the robot there is within %.4g of an obstacle or the border",
                clearance_);
  return b;
}

bool exact_certifier::certified(const kinematics::curve& c) const {
  // Why a sample covers an interval: on a line every point of the robot moves as the
  // reference point, by the arc length; on an arc of radius R it turns about the arc's
  // centre, at most R + reach from it, by (arc length) / R, so it moves at most
  // (1 + reach / R) x the arc length. A sample at clearance c leaves the robot at least
  // clearance / 2 away over (c - clearance / 2) / k of arc length either side.
  const auto segs = c.segments();
  if (segs.empty()) return certified(c.start()) && certified(c.goal());
  struct gap {
    std::size_t seg;
    double a, b; // arc lengths along the segment, closed
  };
  std::array<kinematics::pose, kinematics::curve::max_segments> knot;
  std::array<double, kinematics::curve::max_segments> factor{};
  std::vector<gap> todo, next;
  double s0 = 0;
  for (std::size_t i = 0; i < segs.size(); ++i) {
    knot[i] = c.at(s0);
    factor[i] = segs[i].type == kinematics::steer::straight ? 1.0 : arc_factor_;
    // Each sample covers at least clearance / k of the segment, so this bounds its samples.
    if (segs[i].length * factor[i] / clearance_ > 1e8)
      throw input_error("expected at most 1e8 samples of a curve, got a turning radius this "
                        "small against the robot");
    todo.push_back({i, 0.0, segs[i].length});
    s0 += segs[i].length;
  }
  const double half = 0.5 * clearance_;
  // Breadth first: every gap's middle before any gap's halves, so a curve through an
  // obstacle is refused after a few samples wherever the obstacle lies.
  while (!todo.empty()) {
    next.clear();
    for (const gap& g : todo) {
      const double m = 0.5 * (g.a + g.b), k = factor[g.seg];
      const auto& sg = segs[g.seg];
      const kinematics::pose q =
          kinematics::advance(knot[g.seg], sg.type, sg.direction * m, radius());
      // No more clearance than covers the whole gap is needed.
      const double cap = half + k * 0.5 * (g.b - g.a) * (1 + 1e-9) + 1e-12;
      const double cl = clearance_at(q, std::max(cap, clearance_));
      if (!(cl >= clearance_)) return false;
      const double r = (cl - half) / k;
      if (m - r > g.a) next.push_back({g.seg, g.a, m - r});
      if (m + r < g.b) next.push_back({g.seg, m + r, g.b});
    }
    std::swap(todo, next);
  }
  return true;
}

double default_clearance(const geometry::polygon& robot) {
  return 1e-3 * geometry::reach(robot);
}

double default_step(const cspace& cs, double radius) {
  const double turn_arc = cs.three_d() ? radius * cs.grid.dtheta : cs.grid.cell;
  return std::min(cs.grid.cell, turn_arc) / 8.0;
}

} // namespace wenn::planning
