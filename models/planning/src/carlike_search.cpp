#include "carlike_search.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

namespace wenn::planning::detail {
namespace {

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

} // namespace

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
                                              const costs& k, double bound, std::size_t reach,
                                              bool first_only) {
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

namespace {

// Rounds of the chain search over the car path itself: stops every `spacing_in_radii`
// turning radii of arc length along it (curves joining stops up to `reach` apart), each
// at the path's heading there and turned a little either way, so the chain can
// straighten what the shortcuts left; a round that gains nothing ends them.
void refine_at(const certifier& cert, carlike_path& path, const costs& k, int rounds,
               double spacing_in_radii, std::size_t reach) {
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

} // namespace

// A joint can only land on a stop, so each spacing gives the chain other places for its
// joints; spacings that are not multiples of each other (0.5, 0.37, 0.29) took case 4
// from 30.865 to 30.843 (bench/carlike_vs_ompl/README.md). The first, coarsest spacing
// lets a curve skip 12 stops (6 radii); the finer ones only straighten locally, 6 stops,
// which found the same paths on the benchmark's scenarios in less time.
void refine(const certifier& cert, carlike_path& path, const costs& k, int rounds,
            const std::vector<double>& spacings) {
  for (std::size_t i = 0; i < spacings.size(); ++i)
    refine_at(cert, path, k, rounds, spacings[i], i == 0 ? 12 : 6);
}

// The joints between the pieces moved off the path, a pattern search over the poses
// between the curves: each inner joint's pose in turn is moved by h along its heading,
// across it, or both, turned by h / R or not (14 moves), the two pieces around it
// replaced by the cheapest curves to and from the moved pose, and the move kept when the
// path costs less and both curves are certified; two pieces are joined by one cheapest
// curve where that is certified and cheaper. A pass over every joint that gains nothing
// halves h, from R / 4 down to R / 1000; at most `passes` passes at one h.
void polish(const certifier& cert, carlike_path& path, const costs& k, int passes) {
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

} // namespace wenn::planning::detail
