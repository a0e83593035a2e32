#include "wenn/planning/carlike.hpp"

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

// What a path costs (carlike_options): forward arc length, reverse arc length at
// `reverse` each, and `reversal` a change of direction.
struct costs {
  double reverse = 1, reversal = 0;
  // A lower bound on the cost of any path between points this far apart.
  double floor(double distance) const { return std::min(1.0, reverse) * distance; }
  bool plain() const { return reverse == 1 && reversal == 0; }
};

// A curve's own cost: its segments and the cusps between them.
double curve_cost(const kinematics::curve& c, const costs& k) {
  double forward = 0, reverse = 0;
  int cusps = 0, last = 0;
  for (const auto& sg : c.segments()) {
    (sg.direction > 0 ? forward : reverse) += sg.length;
    if (last != 0 && sg.direction != last) ++cusps;
    last = sg.direction;
  }
  return forward + k.reverse * reverse + k.reversal * cusps;
}

int first_direction(const kinematics::curve& c) {
  return c.segments().empty() ? 0 : c.segments().front().direction;
}

int last_direction(const kinematics::curve& c) {
  return c.segments().empty() ? 0 : c.segments().back().direction;
}

// The 48 words' candidates with their costs, cheapest first; of equal costs, fewer
// segments first (a word degenerating to a shorter one), then the words' order.
std::vector<std::pair<double, kinematics::curve>>
by_cost(const kinematics::pose& from, const kinematics::pose& to, double radius, const costs& k) {
  std::vector<std::pair<double, kinematics::curve>> all;
  for (auto& c : kinematics::candidates(from, to, radius)) {
    const double v = curve_cost(c, k);
    all.emplace_back(v, std::move(c));
  }
  std::stable_sort(all.begin(), all.end(), [](const auto& x, const auto& y) {
    const double tie = 1e-14 * (1 + std::abs(x.first));
    if (std::abs(x.first - y.first) > tie) return x.first < y.first;
    return x.second.segments().size() < y.second.segments().size();
  });
  return all;
}

// The cheapest certified curve of the 48 words' candidates.
std::optional<kinematics::curve> cheapest_certified(const certifier& cert,
                                                    const kinematics::pose& from,
                                                    const kinematics::pose& to, const costs& k) {
  for (auto& [v, c] : by_cost(from, to, cert.radius(), k))
    if (cert.certified(c)) return std::move(c);
  return std::nullopt;
}

// Configurations for a chain: at[i] holds the poses that stop i may take (the first and
// the last stop one pose each: the exact start and goal).
using stops = std::vector<std::vector<kinematics::pose>>;

// Adds `p` to `stop` when it is certified and not already there.
void add_pose(const certifier& cert, std::vector<kinematics::pose>& stop,
              const kinematics::pose& p) {
  for (const auto& o : stop)
    if ((o.position - p.position).norm() < 1e-12 &&
        std::abs(std::remainder(o.theta - p.theta, two_pi)) < 1e-9)
      return;
  if (cert.certified(p)) stop.push_back(p);
}

// The cheapest chain of certified curves through the stops in their order, one pose of
// each, costing less than `bound` (the path's so far, so the search only looks where it
// can win); empty when there is none. A shortest path over a DAG: stops in order, each
// node's cost final once every earlier one is processed. A node keeps one cost per
// direction of arrival, so a reversal at a joint is charged. Pruned by straight-line
// lower bounds (to the node and on to the goal) and by taking candidates cheapest first.
// `reach`: a curve joins stops at most this many apart; `first_only`: of each pair of
// poses only the cheapest candidate is tried (for the refinement of a path that is
// nearly the cheapest already), else every candidate, cheapest first.
std::vector<kinematics::curve> cheapest_chain(const certifier& cert, const stops& at,
                                              const costs& k, double bound,
                                              std::size_t reach = SIZE_MAX,
                                              bool first_only = false) {
  const std::size_t K = at.size();
  std::vector<kinematics::pose> q;
  for (const auto& s : at) q.push_back(s.front());
  constexpr double inf = std::numeric_limits<double>::infinity();
  struct slot {
    double cost = inf;
    std::size_t from_i = 0, from_h = 0;
    int from_dir = 0;
    std::size_t curve = 0; // into `curves`
  };
  // best[i][h][d]: arrived at heading h of configuration i driving forwards (d = 0) or
  // in reverse (d = 1).
  std::vector<std::vector<std::array<slot, 2>>> best(K);
  for (std::size_t i = 0; i < K; ++i) best[i].resize(at[i].size());
  best[0][0][0].cost = best[0][0][1].cost = 0; // the start: no arrival to reverse from
  std::vector<kinematics::curve> curves;
  std::vector<double> to_goal(K);
  for (std::size_t i = 0; i < K; ++i)
    to_goal[i] = k.floor((q.back().position - q[i].position).norm());
  const double eps = 1e-9 * std::max(1.0, std::isfinite(bound) ? bound : 1.0);

  for (std::size_t i = 0; i + 1 < K; ++i)
    for (std::size_t h = 0; h < at[i].size(); ++h) {
      const auto& here = best[i][h];
      const double lowest = std::min(here[0].cost, here[1].cost);
      if (!(lowest + to_goal[i] < bound - eps)) continue;
      for (std::size_t j = i + 1; j < K && j - i <= reach; ++j) {
        const double apart = (q[j].position - q[i].position).norm();
        const double floor = lowest + k.floor(apart);
        if (!(floor + to_goal[j] < bound - eps)) continue;
        for (std::size_t g = 0; g < at[j].size(); ++g) {
          auto& there = best[j][g];
          // No curve is shorter than the distance, nor than R times the turn (its arcs
          // turn the car by at least that much).
          const double turn =
              cert.radius() * std::abs(std::remainder(at[j][g].theta - at[i][h].theta, two_pi));
          const double least = lowest + k.floor(std::max(apart, turn));
          if (!(least + to_goal[j] < bound - eps)) continue;
          if (!(least < std::max(there[0].cost, there[1].cost) - eps)) continue;
          // The shortest curve first (kinematics::shortest_below prunes its words by the
          // best so far, where the candidates solve all 48): no candidate costs less
          // than min(1, reverse_cost) times its length, and with the plain length it is
          // the cheapest, so when it is free no other is tried. Only a curve that beats
          // the bound (with the plain length, also what node j has) can be kept, so
          // words that cannot are given up early; the limit is a little above, so that
          // rounding leaves the decisions to the checks below.
          double limit = (bound - eps - lowest - to_goal[j]) / std::min(1.0, k.reverse);
          if (k.plain())
            limit = std::min(limit, std::max(there[0].cost, there[1].cost) - eps - lowest);
          const auto below = kinematics::shortest_below(at[i][h], at[j][g], cert.radius(),
                                                        limit + 1e-9 * (1 + std::abs(limit)));
          if (!below) continue;
          const kinematics::curve& sh = *below;
          if (!(lowest + k.floor(sh.length()) + to_goal[j] < bound - eps)) continue;
          std::vector<std::pair<double, kinematics::curve>> cands;
          if (k.plain()) {
            cands.emplace_back(sh.length(), sh);
          } else {
            cands = by_cost(at[i][h], at[j][g], cert.radius(), k);
            if (first_only && cands.size() > 1) cands.resize(1);
          }
          // With the plain length, a second pass over every candidate when the shortest
          // is blocked.
          bool blocked = false;
          for (int pass = 0; pass < 2; ++pass) {
            if (pass == 1) {
              if (!(k.plain() && blocked && !first_only)) break;
              cands = by_cost(at[i][h], at[j][g], cert.radius(), k);
            }
            for (auto& [v, c] : cands) {
              if (!(lowest + v + to_goal[j] < bound - eps)) break; // the rest cost more
              const int d = last_direction(c) < 0 ? 1 : 0;
              // The cheaper way in, with a reversal at the joint charged.
              int via = -1;
              double total = inf;
              for (int a = 0; a < 2; ++a) {
                const int dir = a == 0 ? 1 : -1;
                const double t =
                    here[static_cast<std::size_t>(a)].cost + v +
                    (i > 0 && first_direction(c) != dir && first_direction(c) != 0 ? k.reversal
                                                                                   : 0.0);
                if (t < total) {
                  total = t;
                  via = a;
                }
              }
              if (!(total < there[static_cast<std::size_t>(d)].cost - eps)) {
                if (k.plain()) break; // the others are no shorter
                continue;
              }
              if (!cert.certified(c)) {
                blocked = true;
                continue;
              }
              curves.push_back(std::move(c));
              there[static_cast<std::size_t>(d)] = {total, i, h, via, curves.size() - 1};
              blocked = false;
              if (k.plain()) break; // no other is shorter
            }
          }
        }
      }
    }
  const auto& goal = best[K - 1][0];
  int d = goal[0].cost <= goal[1].cost ? 0 : 1;
  if (!(goal[static_cast<std::size_t>(d)].cost < bound - eps)) return {};
  std::vector<kinematics::curve> chain;
  std::size_t i = K - 1, h = 0;
  while (i > 0) {
    const slot& s = best[i][h][static_cast<std::size_t>(d)];
    chain.push_back(curves[s.curve]);
    i = s.from_i;
    h = s.from_h;
    d = s.from_dir;
  }
  std::reverse(chain.begin(), chain.end());
  return chain;
}

// Rounds of the chain search over the car path itself: stops every `spacing_in_radii`
// turning radii of arc length along it (curves joining stops up to 12 apart), each at
// the path's heading there and turned a little either way, so the chain can straighten
// what the shortcuts left; a round that gains nothing ends them.
void refine(const certifier& cert, carlike_path& path, const costs& k, int rounds,
            double spacing_in_radii) {
  constexpr std::size_t reach = 12; // stops a curve may skip ahead
  const double spacing = spacing_in_radii * cert.radius();
  for (int r = 0; r < rounds; ++r) {
    const double total = path.length();
    // In double first: a turning radius far too fine for its path (turning_radius_tiny.ws,
    // refused later by the samples' memory guard) asks for more stops than an int holds.
    const double wanted = std::ceil(total / spacing) + 1;
    if (!(wanted <= 1e6)) return;
    const int n = std::max(2, static_cast<int>(wanted));
    stops at(static_cast<std::size_t>(n));
    double base = 0;
    std::size_t piece = 0;
    for (int i = 0; i < n; ++i) {
      const double s = total * i / (n - 1);
      while (piece + 1 < path.pieces.size() && s > base + path.pieces[piece].length()) {
        base += path.pieces[piece].length();
        ++piece;
      }
      const auto& c = path.pieces[piece];
      const kinematics::pose p =
          i == 0 ? path.pieces.front().start()
                 : (i + 1 == n ? path.pieces.back().goal() : c.at(std::min(s - base, c.length())));
      auto& stop = at[static_cast<std::size_t>(i)];
      stop.push_back(p);
      if (i == 0 || i + 1 == n) continue;
      for (const double turn : {0.08, -0.08}) add_pose(cert, stop, {p.position, p.theta + turn});
    }
    const double before = path.cost(k.reverse, k.reversal);
    auto chain = cheapest_chain(cert, at, k, before, reach, true);
    if (chain.empty()) return;
    path.pieces = std::move(chain);
    if (!(path.cost(k.reverse, k.reversal) < before - 1e-6 * std::max(1.0, before))) return;
  }
}

// The joints between the pieces moved off the path, a pattern search over the poses
// between the curves: each inner joint's pose in turn is moved by h along its heading,
// across it, or both, turned by h / R or not (14 moves), the two pieces around it
// replaced by the cheapest curves to and from the moved pose, and the move kept when the
// path costs less and both curves are certified; two pieces are joined by one cheapest
// curve where that is certified and cheaper. A pass over every joint that gains nothing
// halves h, from R / 4 down to R / 1000; at most `passes` passes at one h.
void polish(const certifier& cert, carlike_path& path, const costs& k, int passes = 6) {
  const double R = cert.radius();
  auto cheapest = [&](const kinematics::pose& from, const kinematics::pose& to) {
    if (k.plain()) return kinematics::shortest(from, to, R);
    auto all = by_cost(from, to, R, k);
    return std::move(all.front().second);
  };
  carlike_path trial;
  for (double h = 0.25 * R; h >= 1e-3 * R; h *= 0.5) {
    for (int pass = 0; pass < passes; ++pass) {
      bool gained = false;
      for (std::size_t j = 1; j < path.pieces.size(); ++j) {
        const double now = path.cost(k.reverse, k.reversal);
        const double eps = 1e-9 * std::max(1.0, now);
        const kinematics::pose a = path.pieces[j - 1].start(), b = path.pieces[j].goal();
        // The two pieces as one.
        {
          trial.pieces = path.pieces;
          trial.pieces[j - 1] = cheapest(a, b);
          trial.pieces.erase(trial.pieces.begin() + static_cast<std::ptrdiff_t>(j));
          if (trial.cost(k.reverse, k.reversal) < now - eps &&
              cert.certified(trial.pieces[j - 1])) {
            path.pieces = std::move(trial.pieces);
            gained = true;
            --j;
            continue;
          }
        }
        const kinematics::pose p = path.pieces[j].start();
        const Eigen::Vector2d along(std::cos(p.theta), std::sin(p.theta));
        const Eigen::Vector2d across(-along.y(), along.x());
        const double t = h / R;
        const std::array<kinematics::pose, 14> moves = {
            kinematics::pose{p.position + h * across, p.theta + t},
            kinematics::pose{p.position + h * across, p.theta - t},
            kinematics::pose{p.position - h * across, p.theta + t},
            kinematics::pose{p.position - h * across, p.theta - t},
            kinematics::pose{p.position + h * along, p.theta + t},
            kinematics::pose{p.position + h * along, p.theta - t},
            kinematics::pose{p.position - h * along, p.theta + t},
            kinematics::pose{p.position - h * along, p.theta - t},
            kinematics::pose{p.position + h * along, p.theta},
            kinematics::pose{p.position - h * along, p.theta},
            kinematics::pose{p.position + h * across, p.theta},
            kinematics::pose{p.position - h * across, p.theta},
            kinematics::pose{p.position, p.theta + h / R},
            kinematics::pose{p.position, p.theta - h / R}};
        for (const auto& m : moves) {
          const double before = path.cost(k.reverse, k.reversal);
          const kinematics::curve c1 = cheapest(a, m), c2 = cheapest(m, b);
          // Without a cost per reversal the path's cost is its pieces' costs: the quick
          // refusal before the whole path is costed.
          if (k.reversal == 0 &&
              !(curve_cost(c1, k) + curve_cost(c2, k) <
                curve_cost(path.pieces[j - 1], k) + curve_cost(path.pieces[j], k) - eps))
            continue;
          trial.pieces = path.pieces;
          trial.pieces[j - 1] = c1;
          trial.pieces[j] = c2;
          const double c = trial.cost(k.reverse, k.reversal);
          if (!(c < before - eps)) continue;
          if (!cert.certified(trial.pieces[j - 1]) || !cert.certified(trial.pieces[j])) continue;
          path.pieces = std::move(trial.pieces);
          gained = true;
        }
      }
      if (!gained) break;
    }
  }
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
  refine(cert, out, k, options.refine_rounds, options.refine_spacing);
  if (options.polish) polish(cert, out, k);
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
