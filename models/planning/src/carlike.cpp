#include "wenn/planning/carlike.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <random>

namespace wenn::planning {
namespace {

constexpr double two_pi = 2.0 * std::numbers::pi;

// The cells i whose closed box [c0 + i cell - half, c0 + i cell + half] meets [lo, hi],
// widened by a relative 1e-9 so that rounding can only add cells.
std::pair<std::int64_t, std::int64_t> cells_meeting(double lo, double hi, double c0, double cell,
                                                    double half) {
  const double slack = 1e-9 * std::max({1.0, std::abs(lo), std::abs(hi), std::abs(c0)});
  return {static_cast<std::int64_t>(std::ceil((lo - slack - c0 - half) / cell)),
          static_cast<std::int64_t>(std::floor((hi + slack - c0 + half) / cell))};
}

double wrap_2pi(double a) {
  a = std::fmod(a, two_pi);
  if (a < 0) a += two_pi;
  return a >= two_pi ? 0.0 : a;
}

std::string pose_text(const kinematics::pose& q) {
  char b[96];
  std::snprintf(b, sizeof b, "(%.6g, %.6g, %.6g deg)", q.position.x(), q.position.y(),
                q.theta * 180.0 / std::numbers::pi);
  return b;
}

// The part of `c` between arc lengths a < b, as a curve of its own (at most c's
// segments). Its ends are c's own poses there, exactly c's start or goal at 0 and length.
kinematics::curve part(const kinematics::curve& c, double a, double b) {
  std::vector<kinematics::segment> segs;
  double s0 = 0;
  for (const auto& sg : c.segments()) {
    const double lo = std::max(a, s0), hi = std::min(b, s0 + sg.length);
    if (hi - lo > 1e-12 * c.radius()) segs.push_back({sg.type, sg.direction, hi - lo});
    s0 += sg.length;
  }
  const kinematics::pose from = a <= 0 ? c.start() : c.at(a);
  const kinematics::pose to = b >= c.length() ? c.goal() : c.at(b);
  return kinematics::curve(from, to, c.radius(), segs);
}

// Uniform in [0, 1) from the top 53 bits: the same on every standard library, unlike
// std::uniform_real_distribution, so a seed repeats a run everywhere.
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// The shortest certified curve of the 48 words' candidates: the shortest Reeds-Shepp
// curve when that one is free, else the next shortest that is.
std::optional<kinematics::curve> shortest_certified(const cell_certifier& cert,
                                                    const kinematics::pose& from,
                                                    const kinematics::pose& to) {
  const kinematics::curve best = kinematics::shortest(from, to, cert.radius());
  if (cert.certified(best)) return best;
  auto all = kinematics::candidates(from, to, cert.radius());
  std::stable_sort(all.begin(), all.end(),
                   [](const auto& x, const auto& y) { return x.length() < y.length(); });
  for (const auto& c : all)
    if (cert.certified(c)) return c;
  return std::nullopt;
}

} // namespace

cell_certifier::cell_certifier(const cspace& cs, std::span<const std::uint8_t> occupancy,
                               double radius, double step)
    : cs_(cs), occ_(occupancy), radius_(radius), step_(step) {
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
  const double t = wrap_2pi(q.theta), w = h / radius_;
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
  // sample() cuts every segment into pieces of at most ds: each point of the curve is
  // within ds / 2 of arc length of a sample, hence inside that sample's box.
  for (const auto& p : kinematics::sample(c, step_))
    if (!certified(p.q)) return false;
  return true;
}

double default_step(const cspace& cs, double radius) {
  const double turn_arc = cs.three_d() ? radius * cs.grid.dtheta : cs.grid.cell;
  return std::min(cs.grid.cell, turn_arc) / 8.0;
}

double carlike_path::length() const {
  double l = 0;
  for (const auto& c : pieces) l += c.length();
  return l;
}

int carlike_path::reversals() const {
  int n = 0, last = 0;
  for (const auto& c : pieces)
    for (const auto& sg : c.segments()) {
      if (last != 0 && sg.direction != last) ++n;
      last = sg.direction;
    }
  return n;
}

std::string carlike_path::words() const {
  std::string w;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (i) w += " | ";
    w += pieces[i].word();
  }
  return w;
}

carlike_path to_carlike(const cspace& cs, std::span<const double> rows,
                        const kinematics::pose& start, const kinematics::pose& goal,
                        const carlike_options& options) {
  const double R = options.radius;
  const cell_certifier cert(cs, options.certify_protective_layer ? cs.occupancy : cs.box_occupancy,
                            R, options.step > 0 ? options.step : default_step(cs, R));
  carlike_path out;
  if (!cert.certified(start)) {
    out.why = "the exact start pose " + pose_text(start) +
              " is not certified: a cell its box meets is blocked or off the grid";
    return out;
  }
  if (!cert.certified(goal)) {
    out.why = "the exact goal pose " + pose_text(goal) +
              " is not certified: a cell its box meets is blocked or off the grid";
    return out;
  }

  // The path's configurations, its ends the exact poses rather than their cells' centres
  // (a pose's certified box lies in cells the holonomic path's end cell neighbours).
  std::vector<kinematics::pose> q;
  for (std::size_t r = 0; r + 2 < rows.size(); r += 3)
    q.push_back({Eigen::Vector2d(rows[r], rows[r + 1]), rows[r + 2]});
  if (q.size() < 2) q.resize(2);
  q.front() = start;
  q.back() = goal;
  // Length along the holonomic path, a turn on the spot counted as the arc R * dtheta the
  // car would need for it, so every step has a length and halving always moves.
  std::vector<double> cum(q.size(), 0.0);
  for (std::size_t i = 1; i < q.size(); ++i)
    cum[i] = cum[i - 1] + (q[i].position - q[i - 1].position).norm() +
             R * std::abs(std::remainder(q[i].theta - q[i - 1].theta, two_pi));

  // Section 4.6.2: the whole path as one curve; a curve that collides is split into two
  // halves of equal length at a configuration, each treated the same way.
  auto join = [&](auto& self, std::size_t a, std::size_t b) -> bool {
    if (auto c = shortest_certified(cert, q[a], q[b])) {
      out.pieces.push_back(*c);
      return true;
    }
    if (b - a <= 1) {
      out.why = "no Reeds-Shepp curve of turning radius " + std::to_string(R) +
                " joins holonomic step " + std::to_string(a) + " -> " + std::to_string(b) + ", " +
                pose_text(q[a]) + " to " + pose_text(q[b]) + ", in free cells";
      return false;
    }
    const double half = 0.5 * (cum[a] + cum[b]);
    std::size_t m = a + 1;
    for (std::size_t k = a + 1; k < b; ++k)
      if (std::abs(cum[k] - half) < std::abs(cum[m] - half)) m = k;
    return self(self, a, m) && self(self, m, b);
  };
  if (!join(join, 0, q.size() - 1)) {
    out.pieces.clear();
    return out;
  }
  out.found = true;
  out.length_before_shortcut = out.length();
  out.pieces_before_shortcut = static_cast<int>(out.pieces.size());

  // The optimisation of section 4.6.2: two random configurations along the path, joined
  // by the shortest curve when it is certified and shorter than the path between them.
  std::mt19937_64 rng(options.seed);
  for (int it = 0; it < options.shortcut_iterations; ++it) {
    const double total = out.length();
    double s1 = unit(rng) * total, s2 = unit(rng) * total;
    if (s1 > s2) std::swap(s1, s2);
    if (s2 - s1 <= 1e-9 * std::max(1.0, total)) continue;
    // Pieces a and b hold s1 and s2, at la and lb along them.
    std::size_t a = 0, b = 0;
    double base = 0, la = 0, lb = 0;
    for (std::size_t i = 0; i < out.pieces.size(); ++i) {
      const double l = out.pieces[i].length();
      if (s1 >= base && (s1 < base + l || i + 1 == out.pieces.size())) {
        a = i;
        la = s1 - base;
      }
      if (s2 >= base && (s2 < base + l || i + 1 == out.pieces.size())) {
        b = i;
        lb = s2 - base;
      }
      base += l;
    }
    const auto& pa = out.pieces[a];
    const auto& pb = out.pieces[b];
    la = std::min(la, pa.length());
    lb = std::min(lb, pb.length());
    const kinematics::pose q1 = la <= 0 ? pa.start() : pa.at(la);
    const kinematics::pose q2 = lb >= pb.length() ? pb.goal() : pb.at(lb);
    const kinematics::curve c = kinematics::shortest(q1, q2, R);
    if (!(c.length() < (s2 - s1) - 1e-9 * std::max(1.0, total))) continue;
    if (!cert.certified(c)) continue;
    // The parts kept of pieces a and b are certified again as curves of their own.
    std::vector<kinematics::curve> next(out.pieces.begin(),
                                        out.pieces.begin() + static_cast<std::ptrdiff_t>(a));
    bool ok = true;
    if (la > 1e-12 * R) {
      next.push_back(part(pa, 0, la));
      ok = cert.certified(next.back());
    }
    next.push_back(c);
    if (ok && pb.length() - lb > 1e-12 * R) {
      next.push_back(part(pb, lb, pb.length()));
      ok = cert.certified(next.back());
    }
    if (!ok) continue;
    next.insert(next.end(), out.pieces.begin() + static_cast<std::ptrdiff_t>(b) + 1,
                out.pieces.end());
    out.pieces = std::move(next);
    ++out.shortcuts;
  }
  return out;
}

std::vector<double> sample_rows(const carlike_path& path, double step) {
  std::vector<double> rows;
  for (const auto& c : path.pieces)
    for (const auto& p : kinematics::sample(c, step)) {
      const double x = p.q.position.x(), y = p.q.position.y(), t = wrap_2pi(p.q.theta);
      const std::size_t n = rows.size();
      // A joint, or a piece of no length, repeats the last row: keep one row, with the
      // direction of travel onwards.
      if (n >= 4 && std::abs(rows[n - 4] - x) < 1e-12 && std::abs(rows[n - 3] - y) < 1e-12 &&
          std::abs(std::remainder(rows[n - 2] - t, two_pi)) < 1e-9) {
        rows[n - 1] = p.direction;
        continue;
      }
      rows.insert(rows.end(), {x, y, t, static_cast<double>(p.direction)});
    }
  return rows;
}

} // namespace wenn::planning
