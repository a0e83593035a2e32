#include "wenn/planning/carlike.hpp"

#include "carlike_search.hpp"

#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

namespace wenn::planning {
namespace {

using namespace detail;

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

} // namespace

double carlike_path::length() const {
  double l = 0;
  for (const auto& c : pieces) l += c.length();
  return l;
}

double carlike_path::reverse_length() const {
  double r = 0;
  for (const auto& c : pieces)
    for (const auto& sg : c.segments())
      if (sg.direction < 0) r += sg.length;
  return r;
}

double carlike_path::cost(double reverse_cost, double reversal_cost) const {
  const double r = reverse_length();
  return (length() - r) + reverse_cost * r + reversal_cost * reversals();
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
  std::optional<geometry::exact_collision_checker> exact;
  std::optional<cell_certifier> cells;
  std::optional<exact_certifier> by_polygons;
  if (options.certify == carlike_options::certification::exact) {
    exact.emplace(cs.workspace, cs.robot);
    by_polygons.emplace(*exact, R,
                        options.clearance > 0 ? options.clearance : default_clearance(cs.robot));
  } else {
    cells.emplace(cs, options.certify_protective_layer ? cs.occupancy : cs.box_occupancy, R,
                  options.step > 0 ? options.step : default_step(cs, R));
  }
  const certifier& cert = by_polygons ? static_cast<const certifier&>(*by_polygons) : *cells;
  carlike_path out;
  if (!cert.certified(start)) {
    out.why = "the exact start pose " + pose_text(start) + " is not certified: " + cert.refusal();
    return out;
  }
  if (!cert.certified(goal)) {
    out.why = "the exact goal pose " + pose_text(goal) + " is not certified: " + cert.refusal();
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

  const costs k{options.reverse_cost, options.reversal_cost};
  // Section 4.6.2: the whole path as one curve; a curve that collides is split into two
  // halves of equal length at a configuration, each treated the same way.
  auto join = [&](auto& self, std::size_t a, std::size_t b) -> bool {
    if (auto c = cheapest_certified(cert, q[a], q[b], k)) {
      out.pieces.push_back(*c);
      return true;
    }
    if (b - a <= 1) {
      out.why = "no Reeds-Shepp curve of turning radius " + std::to_string(R) +
                " joins holonomic step " + std::to_string(a) + " -> " + std::to_string(b) + ", " +
                pose_text(q[a]) + " to " + pose_text(q[b]) + " that is certified";
      return false;
    }
    const double half = 0.5 * (cum[a] + cum[b]);
    std::size_t m = a + 1;
    for (std::size_t k = a + 1; k < b; ++k)
      if (std::abs(cum[k] - half) < std::abs(cum[m] - half)) m = k;
    return self(self, a, m) && self(self, m, b);
  };
  const bool split = join(join, 0, q.size() - 1);
  if (!split && !options.chain_search) {
    out.pieces.clear();
    return out;
  }
  out.length_of_splitting = split ? out.length() : 0;
  if (options.chain_search) {
    // The holonomic path's configurations, each inner one also headed along the path
    // either way; with `wide`, also half an orientation layer either side of each of
    // those three (a car may pass a gap at a heading between the path's and its
    // direction).
    auto stops_of = [&](bool wide) {
      stops at(q.size());
      for (std::size_t i = 0; i < q.size(); ++i) {
        at[i].push_back(q[i]);
        if (i == 0 || i + 1 == q.size()) continue;
        const Eigen::Vector2d d = q[i + 1].position - q[i - 1].position;
        if (d.norm() == 0) continue;
        const double t = std::atan2(d.y(), d.x());
        add_pose(cert, at[i], {q[i].position, t});
        add_pose(cert, at[i], {q[i].position, t + std::numbers::pi});
        if (wide)
          for (const double h : {q[i].theta, t, t + std::numbers::pi})
            for (const double turn : {-0.5, 0.5})
              add_pose(cert, at[i], {q[i].position, h + turn * cs.grid.dtheta});
      }
      return at;
    };
    // Of each pair, the cheapest candidate alone: trying them all found the same chain
    // on case 4 in three times the time (bench_carlike). When the splitting failed (a
    // holonomic step, such as a turn on the spot in a narrow gap, that no certified curve
    // joins), any chain will do: the configurations may skip that step, every candidate
    // of a pair is tried, nothing bounds the cost, and when the three headings give no
    // chain the wide stops are tried (three times the nodes, so only then).
    constexpr double unbounded = std::numeric_limits<double>::infinity();
    auto chain = split ? cheapest_chain(cert, stops_of(false), k, out.cost(k.reverse, k.reversal),
                                        SIZE_MAX, true)
                       : cheapest_chain(cert, stops_of(false), k, unbounded);
    if (chain.empty() && !split) chain = cheapest_chain(cert, stops_of(true), k, unbounded);
    if (!chain.empty()) {
      out.pieces = std::move(chain);
      out.why.clear();
    } else if (!split) {
      out.pieces.clear();
      return out; // with the splitting's why
    }
  }
  out.found = true;
  out.length_before_shortcut = out.length();
  out.pieces_before_shortcut = static_cast<int>(out.pieces.size());

  // The optimisation of section 4.6.2: two random configurations along the path, joined
  // by the cheapest curve when it is certified and the whole path costs less with it.
  std::mt19937_64 rng(options.seed);
  for (int it = 0; it < options.shortcut_iterations; ++it) {
    const double total = out.length();
    const double total_cost = out.cost(k.reverse, k.reversal);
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
    const auto cands = by_cost(q1, q2, R, k);
    if (cands.empty()) continue;
    const kinematics::curve& c = cands.front().second;
    // With the plain length for cost, no longer than the section it replaces: the
    // quick refusal before anything is certified (the whole path is costed below).
    if (k.plain() && !(c.length() < (s2 - s1) - 1e-9 * std::max(1.0, total))) continue;
    // The path with the shortcut: pieces before a, the part kept of a, the shortcut, the
    // part kept of b, pieces after b. Its cost first, then the new curves' certification
    // (the shortcut, likeliest to be blocked, before the parts, which are certified again
    // as curves of their own).
    carlike_path trial;
    auto& next = trial.pieces;
    next.assign(out.pieces.begin(), out.pieces.begin() + static_cast<std::ptrdiff_t>(a));
    const bool part_a = la > 1e-12 * R, part_b = pb.length() - lb > 1e-12 * R;
    if (part_a) next.push_back(part(pa, 0, la));
    const std::size_t at_c = next.size();
    next.push_back(c);
    if (part_b) next.push_back(part(pb, lb, pb.length()));
    next.insert(next.end(), out.pieces.begin() + static_cast<std::ptrdiff_t>(b) + 1,
                out.pieces.end());
    if (!(trial.cost(k.reverse, k.reversal) < total_cost - 1e-9 * std::max(1.0, total_cost)))
      continue;
    if (!cert.certified(c)) continue;
    if (part_a && !cert.certified(next[at_c - 1])) continue;
    if (part_b && !cert.certified(next[at_c + 1])) continue;
    out.pieces = std::move(next);
    ++out.shortcuts;
  }
  refine(cert, out, k, options.refine_rounds, options.refine_spacings);
  if (options.polish) polish(cert, out, k);
  return out;
}

std::vector<double> sample_rows(const carlike_path& path, double step) {
  std::vector<double> rows;
  for (const auto& c : path.pieces)
    for (const auto& p : kinematics::sample(c, step)) {
      const double x = p.q.position.x(), y = p.q.position.y(), t = kinematics::wrap_2pi(p.q.theta);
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
