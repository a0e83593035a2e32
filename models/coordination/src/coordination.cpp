// The coordination diagram of section 4.6.3 over k paths, and the schedule through it.
#include "wenn/coordination/coordination.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <deque>
#include <numeric>
#include <set>

namespace wenn::coordination {
namespace {

// Rounding may only block more: distances are compared with this relative slack.
constexpr double slack = 1e-9;

geometry::polygon placed(const robot_path& p, index_t i) {
  const auto& q = p.sample(i);
  return geometry::place(p.robot(), q.position.x(), q.position.y(), q.theta);
}

// The robots in a message, as the scenario numbers them (d.names, when set).
std::string names(const std::vector<int>& robots, const std::vector<int>& numbers) {
  std::string s;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (i) s += i + 1 == robots.size() ? " and " : ", ";
    const int r = robots[i];
    s += robot_name(numbers.empty() ? r : numbers[static_cast<std::size_t>(r)]);
  }
  return s;
}

// Where a path's reference point can be within half a sample of a sample, grown by the
// robot's reach: the robot never leaves this box. Two robots whose boxes are apart
// (by more than the circle test's slack) are apart at every pair of samples.
struct extent {
  Eigen::Vector2d lo, hi;
};
extent extent_of(const robot_path& p) {
  extent e{p.sample(0).position, p.sample(0).position};
  for (index_t i = 1; i < p.size(); ++i) {
    e.lo = e.lo.cwiseMin(p.sample(i).position);
    e.hi = e.hi.cwiseMax(p.sample(i).position);
  }
  const double grow = geometry::reach(p.robot()) + p.reference_step() / 2;
  e.lo.array() -= grow;
  e.hi.array() += grow;
  return e;
}
bool apart(const extent& a, const extent& b) {
  const double margin = slack * (1 + (a.hi - a.lo).norm() + (b.hi - b.lo).norm());
  return a.hi.x() + margin < b.lo.x() || b.hi.x() + margin < a.lo.x() ||
         a.hi.y() + margin < b.lo.y() || b.hi.y() + margin < a.lo.y();
}

// The pair test of pair_table over every pair of samples, calling hit(i, j) for each
// blocked pair; hit returns false to stop the scan.
template <typename Hit>
void scan_pairs(const robot_path& a, const robot_path& b, collision_test test, Hit hit) {
  if (apart(extent_of(a), extent_of(b))) return;
  const index_t na = a.size(), nb = b.size();
  const double ra = geometry::reach(a.robot()), rb = geometry::reach(b.robot());
  // Within half a sample of sample i, the reference point is within reference_step / 2
  // of its place at i, and every point of the robot within point_step / 2.
  const double circle_gap = ra + rb + (a.reference_step() + b.reference_step()) / 2;
  const double polygon_gap = (a.point_step() + b.point_step()) / 2;
  std::vector<geometry::polygon> pb(static_cast<std::size_t>(nb));
  std::vector<std::uint8_t> placed_b(static_cast<std::size_t>(nb), 0);
  for (index_t i = 0; i < na; ++i) {
    const auto& qa = a.sample(i);
    geometry::polygon pa;
    for (index_t j = 0; j < nb; ++j) {
      const double d = (qa.position - b.sample(j).position).norm();
      // The bounding circles of section 4.6.3, grown by the travel within the boxes.
      bool blocked = d <= circle_gap * (1 + slack);
      if (blocked && test == collision_test::polygons) {
        // Polygons placed only where the circles do not already decide.
        if (pa.empty()) pa = placed(a, i);
        auto& q = pb[static_cast<std::size_t>(j)];
        if (!placed_b[static_cast<std::size_t>(j)]) {
          q = placed(b, j);
          placed_b[static_cast<std::size_t>(j)] = 1;
        }
        const double gap = geometry::distance(pa, q);
        blocked = gap <= polygon_gap + slack * (1 + circle_gap);
      }
      if (blocked && !hit(i, j)) return;
    }
  }
}

// Whether the pair table (n_a x n_b) has a route from (0, 0) to the far corner: over
// the 8-neighbourhood when `forward_only` is false, else advancing a, b or both.
bool pair_route(const std::vector<std::uint8_t>& t, index_t na, index_t nb, bool forward_only) {
  if (t.front() || t.back()) return false;
  std::vector<std::uint8_t> seen(t.size(), 0);
  if (forward_only) {
    for (index_t i = 0; i < na; ++i)
      for (index_t j = 0; j < nb; ++j) {
        const index_t c = i * nb + j;
        if (t[static_cast<std::size_t>(c)]) continue;
        const bool from = c == 0 || (i > 0 && seen[static_cast<std::size_t>(c - nb)]) ||
                          (j > 0 && seen[static_cast<std::size_t>(c - 1)]) ||
                          (i > 0 && j > 0 && seen[static_cast<std::size_t>(c - nb - 1)]);
        seen[static_cast<std::size_t>(c)] = from;
      }
    return seen.back() != 0;
  }
  std::deque<index_t> queue{0};
  seen[0] = 1;
  while (!queue.empty()) {
    const index_t c = queue.front();
    queue.pop_front();
    const index_t i = c / nb, j = c % nb;
    for (index_t di = -1; di <= 1; ++di)
      for (index_t dj = -1; dj <= 1; ++dj) {
        const index_t u = i + di, v = j + dj;
        if (u < 0 || v < 0 || u >= na || v >= nb) continue;
        const auto n = static_cast<std::size_t>(u * nb + v);
        if (t[n] || seen[n]) continue;
        seen[n] = 1;
        queue.push_back(static_cast<index_t>(n));
      }
  }
  return seen.back() != 0;
}

} // namespace

std::vector<std::uint8_t> pair_table(const robot_path& a, const robot_path& b,
                                     collision_test test) {
  const index_t nb = b.size();
  std::vector<std::uint8_t> t(static_cast<std::size_t>(a.size() * nb), 0);
  scan_pairs(a, b, test, [&](index_t i, index_t j) {
    t[static_cast<std::size_t>(i * nb + j)] = 1;
    return true;
  });
  return t;
}

bool can_meet(const robot_path& a, const robot_path& b) {
  bool met = false;
  scan_pairs(a, b, collision_test::polygons, [&](index_t, index_t) {
    met = true;
    return false;
  });
  return met;
}

std::vector<std::vector<int>> coupled_groups(std::span<const robot_path> paths) {
  const int k = static_cast<int>(paths.size());
  std::vector<int> parent(static_cast<std::size_t>(k));
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](int a) {
    while (parent[static_cast<std::size_t>(a)] != a)
      a = parent[static_cast<std::size_t>(a)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(a)])];
    return a;
  };
  std::vector<extent> ext;
  for (const auto& p : paths) ext.push_back(extent_of(p));
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      const int ra = root(a), rb = root(b);
      // Already coupled (through others): no test needed.
      if (ra == rb || apart(ext[static_cast<std::size_t>(a)], ext[static_cast<std::size_t>(b)]))
        continue;
      if (can_meet(paths[static_cast<std::size_t>(a)], paths[static_cast<std::size_t>(b)]))
        parent[static_cast<std::size_t>(std::max(ra, rb))] = std::min(ra, rb);
    }
  std::vector<std::vector<int>> groups;
  std::vector<int> group_of(static_cast<std::size_t>(k), -1);
  for (int a = 0; a < k; ++a) {
    int& g = group_of[static_cast<std::size_t>(root(a))];
    if (g < 0) {
      g = static_cast<int>(groups.size());
      groups.emplace_back();
    }
    groups[static_cast<std::size_t>(g)].push_back(a);
  }
  return groups;
}

axis_cells axis_cells::fine(index_t samples) {
  axis_cells a;
  a.first.resize(static_cast<std::size_t>(samples) + 1);
  std::iota(a.first.begin(), a.first.end(), index_t{0});
  return a;
}

int field_order(int robots) {
  int order = 0, slots = 0, choose = 1;
  for (int j = 1; j <= robots; ++j) {
    choose = choose * (robots - j + 1) / j; // C(robots, j)
    slots += choose << j;                   // the j-neighbours: C(k, j) 2^j
    if (slots > max_neighbours) break;
    order = j;
  }
  return order;
}

double diagram_cells(std::span<const robot_path> paths) {
  double n = 1;
  for (const auto& p : paths) n *= static_cast<double>(p.size());
  return n;
}

diagram_plan plan_diagram(std::span<const robot_path> paths, collision_test test, axes_kind kind,
                          double cell_budget) {
  const int k = static_cast<int>(paths.size());
  if (k < 2) throw logic_error("coordination: needs at least two robots");
  auto u = [](auto i) { return static_cast<std::size_t>(i); };
  diagram_plan plan;
  plan.fine_cells = diagram_cells(paths);
  // The pair tables over samples, and each sample whether its robot can meet anyone there.
  std::vector<std::vector<std::uint8_t>> tables;
  std::vector<std::vector<std::uint8_t>> meets(u(k));
  for (int a = 0; a < k; ++a) meets[u(a)].assign(u(paths[u(a)].size()), 0);
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      tables.push_back(pair_table(paths[u(a)], paths[u(b)], test));
      plan.pair_robots.emplace_back(a, b);
      const index_t nb = paths[u(b)].size();
      const auto& t = tables.back();
      for (std::size_t c = 0; c < t.size(); ++c)
        if (t[c]) meets[u(a)][c / u(nb)] = meets[u(b)][c % u(nb)] = 1;
    }

  // Each path's runs of samples that meet someone (conflict stretches) and that do not.
  struct run {
    index_t first, length;
    bool conflict;
  };
  std::vector<std::vector<run>> runs(u(k));
  std::vector<index_t> longest(u(k), 1);
  for (int a = 0; a < k; ++a) {
    const auto& m = meets[u(a)];
    for (index_t i = 0; i < static_cast<index_t>(m.size());) {
      index_t j = i;
      while (j < static_cast<index_t>(m.size()) && m[u(j)] == m[u(i)]) ++j;
      runs[u(a)].push_back({i, j - i, m[u(i)] != 0});
      if (m[u(i)]) longest[u(a)] = std::max(longest[u(a)], j - i);
      i = j;
    }
  }
  plan.chunk.assign(u(k), 1);
  auto cells_of = [&](int a, index_t chunk) {
    if (kind == axes_kind::fine) return paths[u(a)].size();
    index_t n = 0;
    for (const auto& r : runs[u(a)]) n += r.conflict ? (r.length + chunk - 1) / chunk : 1;
    return n;
  };
  auto product = [&] {
    double n = 1;
    for (int a = 0; a < k; ++a) n *= static_cast<double>(cells_of(a, plan.chunk[u(a)]));
    return n;
  };
  // Over the budget: the robot with the most cells, of those whose stretches are not yet
  // one cell each, has its stretches' cells doubled.
  while (kind == axes_kind::conflicts && cell_budget > 0 && product() > cell_budget) {
    int pick = -1;
    for (int a = 0; a < k; ++a)
      if (plan.chunk[u(a)] < longest[u(a)] &&
          (pick < 0 || cells_of(a, plan.chunk[u(a)]) > cells_of(pick, plan.chunk[u(pick)])))
        pick = a;
    if (pick < 0) break;
    plan.chunk[u(pick)] *= 2;
  }
  plan.cells = product();
  if (plan.cells > 1e15) return plan; // the caller refuses it; no axes that big are made

  std::vector<std::vector<index_t>> cell_of(u(k)); // sample -> cell
  for (int a = 0; a < k; ++a) {
    axis_cells ax;
    if (kind == axes_kind::fine) {
      ax = axis_cells::fine(paths[u(a)].size());
    } else {
      for (const auto& r : runs[u(a)]) {
        const index_t step = r.conflict ? plan.chunk[u(a)] : r.length;
        for (index_t i = r.first; i < r.first + r.length; i += step) ax.first.push_back(i);
      }
      ax.first.push_back(paths[u(a)].size());
    }
    auto& of = cell_of[u(a)];
    for (index_t c = 0; c < ax.cells(); ++c)
      for (index_t i = ax.first[u(c)]; i <= ax.last_sample(c); ++i) of.push_back(c);
    plan.axes.push_back(std::move(ax));
  }
  // A pair blocks two cells where it blocks any of their samples: the cells' boxes are
  // the unions of their samples' boxes.
  for (std::size_t p = 0; p < tables.size(); ++p) {
    const auto [a, b] = plan.pair_robots[p];
    const index_t na = paths[u(a)].size(), nb = paths[u(b)].size();
    const index_t cb = plan.axes[u(b)].cells();
    std::vector<std::uint8_t> t(u(plan.axes[u(a)].cells() * cb), 0);
    for (index_t i = 0; i < na; ++i)
      for (index_t j = 0; j < nb; ++j)
        if (tables[p][u(i * nb + j)]) t[u(cell_of[u(a)][u(i)] * cb + cell_of[u(b)][u(j)])] = 1;
    plan.pairs.push_back(std::move(t));
  }
  return plan;
}

diagram build_diagram(diagram_plan plan, int order) {
  const int k = static_cast<int>(plan.axes.size());
  if (k < 2) throw logic_error("coordination: needs at least two robots");
  std::vector<index_t> dims;
  for (const auto& a : plan.axes) dims.push_back(a.cells());
  diagram d;
  d.grid = shape(dims);
  d.order = order > 0 ? std::min(order, field_order(k)) : field_order(k);
  d.pairs = std::move(plan.pairs);
  d.pair_robots = std::move(plan.pair_robots);
  d.axes = std::move(plan.axes);
  // Only the pairs that block anything are looked at for every cell.
  std::vector<std::size_t> blocking;
  for (std::size_t p = 0; p < d.pairs.size(); ++p)
    if (std::find(d.pairs[p].begin(), d.pairs[p].end(), 1) != d.pairs[p].end())
      blocking.push_back(p);
  // A cell is an obstacle where any pair collides: walk every cell with its
  // coordinates (an odometer over the axes, the last fastest, as C-order).
  d.occupancy.assign(static_cast<std::size_t>(d.grid.size()), 0);
  std::vector<index_t> c(static_cast<std::size_t>(k), 0);
  for (index_t i = 0; i < d.grid.size(); ++i) {
    std::uint8_t blocked = 0;
    for (std::size_t q = 0; q < blocking.size() && !blocked; ++q) {
      const std::size_t p = blocking[q];
      const auto [a, b] = d.pair_robots[p];
      blocked = d.pairs[p][static_cast<std::size_t>(c[static_cast<std::size_t>(a)] *
                                                        dims[static_cast<std::size_t>(b)] +
                                                    c[static_cast<std::size_t>(b)])];
    }
    d.occupancy[static_cast<std::size_t>(i)] = blocked;
    for (int a = k - 1; a >= 0; --a) {
      if (++c[static_cast<std::size_t>(a)] < dims[static_cast<std::size_t>(a)]) break;
      c[static_cast<std::size_t>(a)] = 0;
    }
  }
  return d;
}

diagram build_diagram(std::span<const robot_path> paths, collision_test test, int order) {
  return build_diagram(plan_diagram(paths, test, axes_kind::fine), order);
}

schedule_result schedule(const diagram& d, std::span<const std::int32_t> activation, bool back_up) {
  const shape& g = d.grid;
  const int k = g.rank();
  const index_t N = g.size();
  if (static_cast<index_t>(activation.size()) != N || static_cast<index_t>(d.occupancy.size()) != N)
    throw logic_error("coordination: activations and diagram differ in size");
  schedule_result r;
  r.robots_count = k;
  const index_t goal = N - 1;
  auto u = [](index_t i) { return static_cast<std::size_t>(i); };

  // The pairs behind a failure: those for which `bad` holds of the pair table alone.
  auto fail = [&](outcome o, auto bad, const std::string& what) {
    r.status = o;
    std::set<int> involved;
    for (std::size_t p = 0; p < d.pairs.size(); ++p) {
      const auto [a, b] = d.pair_robots[p];
      if (bad(d.pairs[p], g.dim(a), g.dim(b))) involved.insert({a, b});
    }
    const bool together = involved.empty();
    if (together)
      for (int a = 0; a < k; ++a) involved.insert(a); // no single pair: all of them at once
    r.robots.assign(involved.begin(), involved.end());
    r.why =
        names(r.robots, d.names) + what + (together ? " (no single pair alone: all together)" : "");
    if (!d.names.empty())
      for (int& a : r.robots) a = d.names[static_cast<std::size_t>(a)];
    return r;
  };

  if (d.occupancy[0])
    return fail(
        outcome::start_collides, [](const auto& t, index_t, index_t) { return t.front() != 0; },
        " collide at their starts");
  if (d.occupancy[u(goal)])
    return fail(
        outcome::goal_collides, [](const auto& t, index_t, index_t) { return t.back() != 0; },
        " collide at their goals");
  if (activation[0] <= 0)
    return fail(
        outcome::blocked,
        [](const auto& t, index_t na, index_t nb) { return !pair_route(t, na, nb, false); },
        " block each other for good: along these paths no schedule keeps them apart");

  // Monotone moves: each mask m advances the robots of its bits by one cell, in
  // ascending order of m; masks advancing more robots than the field's order connects
  // are never taken (so 10 robots of order 1 try 10 moves a cell, not 1023).
  if (k > 31) throw logic_error("coordination: more than 31 robots in one space");
  struct move {
    std::uint32_t mask;
    index_t offset;
    int robots;
  };
  std::vector<move> moves;
  {
    // Every mask of at most d.order bits, by growing each from its highest bit.
    std::vector<std::uint32_t> masks{0};
    for (std::size_t q = 0; q < masks.size(); ++q) {
      const std::uint32_t m = masks[q];
      if (std::popcount(m) >= d.order) continue;
      for (int a = m ? 32 - std::countl_zero(m) : 0; a < k; ++a) masks.push_back(m | 1u << a);
    }
    std::sort(masks.begin(), masks.end());
    for (const std::uint32_t m : masks) {
      if (!m) continue;
      move mv{m, 0, std::popcount(m)};
      for (int a = 0; a < k; ++a)
        if (m & (1u << a)) mv.offset += g.stride(a);
      moves.push_back(mv);
    }
  }
  // live: reachable from the start by advancing, and able to reach the goal so; every
  // live cell but the goal has a live successor, so the descent below cannot stick.
  std::vector<std::uint8_t> from(u(N), 0), to(u(N), 0);
  std::vector<index_t> c(static_cast<std::size_t>(k), 0);
  auto axes_mask = [&](bool low) {
    std::uint32_t m = 0;
    for (int a = 0; a < k; ++a)
      if (low ? c[u(a)] > 0 : c[u(a)] + 1 < g.dim(a)) m |= 1u << a;
    return m;
  };
  for (index_t i = 0; i < N; ++i) {
    if (!d.occupancy[u(i)]) {
      bool ok = i == 0;
      const std::uint32_t low = axes_mask(true);
      for (std::size_t q = 0; q < moves.size() && !ok; ++q)
        ok = (moves[q].mask & ~low) == 0 && from[u(i - moves[q].offset)];
      from[u(i)] = ok;
    }
    for (int a = k - 1; a >= 0; --a) {
      if (++c[u(a)] < g.dim(a)) break;
      c[u(a)] = 0;
    }
  }
  for (int a = 0; a < k; ++a) c[u(a)] = g.dim(a) - 1;
  for (index_t i = N - 1; i >= 0; --i) {
    if (!d.occupancy[u(i)] && from[u(i)]) {
      bool ok = i == goal;
      const std::uint32_t high = axes_mask(false);
      for (std::size_t q = 0; q < moves.size() && !ok; ++q)
        ok = (moves[q].mask & ~high) == 0 && to[u(i + moves[q].offset)];
      to[u(i)] = ok;
    }
    for (int a = k - 1; a >= 0; --a) {
      if (--c[u(a)] >= 0) break;
      c[u(a)] = g.dim(a) - 1;
    }
  }
  if (!to[0] && !back_up)
    return fail(
        outcome::must_back_up,
        [](const auto& t, index_t na, index_t nb) { return !pair_route(t, na, nb, true); },
        " cannot pass each other with every robot moving forward along its path: one would "
        "have to move back out of another's way (coordination_back_up on)");
  if (!to[0]) {
    // Only a route on which some robot moves back along its path out of another's way:
    // the field's own gradient, every move of its neighbourhood (each robot of a move one
    // cell forward or back). The activation is the number of steps to the goal over that
    // neighbourhood, so a neighbour one less always exists and the descent ends there.
    struct signed_move {
      index_t offset;
      std::uint32_t mask, back; ///< the robots that move, and which of them go back
    };
    std::vector<signed_move> all;
    for (const move& m : moves)
      for (std::uint32_t b = m.mask;; b = (b - 1) & m.mask) {
        signed_move sm{0, m.mask, b};
        for (int a = 0; a < k; ++a)
          if (m.mask & (1u << a)) sm.offset += (b & (1u << a) ? -1 : 1) * g.stride(a);
        all.push_back(sm);
        if (b == 0) break;
      }
    index_t i = 0;
    std::fill(c.begin(), c.end(), 0);
    r.steps.insert(r.steps.end(), c.begin(), c.end());
    while (i != goal) {
      const std::uint32_t high = axes_mask(false), low = axes_mask(true);
      const signed_move* best = nullptr;
      for (const signed_move& m : all) {
        // Forward robots need a cell ahead, backward ones a cell behind.
        if (((m.mask & ~m.back) & ~high) != 0 || (m.back & ~low) != 0) continue;
        const std::int32_t aj = activation[u(i + m.offset)];
        if (aj <= 0 || aj >= activation[u(i)]) continue;
        // The smallest activation; of equals, fewer robots going back, then more forward.
        if (!best) {
          best = &m;
          continue;
        }
        const std::int32_t ab = activation[u(i + best->offset)];
        const int mb = std::popcount(m.back), bb = std::popcount(best->back);
        const int mf = std::popcount(m.mask) - mb, bf = std::popcount(best->mask) - bb;
        if (aj < ab || (aj == ab && (mb < bb || (mb == bb && mf > bf)))) best = &m;
      }
      if (!best) throw logic_error("coordination: an active cell without a lower neighbour");
      i += best->offset;
      for (int a = 0; a < k; ++a)
        if (best->mask & (1u << a)) c[u(a)] += best->back & (1u << a) ? -1 : 1;
      r.backs += std::popcount(best->back);
      r.steps.insert(r.steps.end(), c.begin(), c.end());
    }
    return r;
  }

  // The descent: the smallest activation among the live successors; of equals, the move
  // whose robots are soonest at their cells' ends, where to_samples lets them cross
  // (robots waiting there go before one that still has a long cell to drive through;
  // with one cell a sample every robot is always there), then the one advancing more
  // robots, then the robots that advanced last (a robot under way keeps going rather than the
  // schedule switching between equal ways), then the lower offset. `pos` follows each
  // robot's sample as to_samples moves it.
  index_t i = 0;
  std::uint32_t last = 0;
  std::fill(c.begin(), c.end(), 0);
  std::vector<index_t> pos(u(k), 0);
  auto end_of = [&](int a) {
    return d.axes.empty() ? pos[u(a)] : d.axes[u(a)].last_sample(c[u(a)]);
  };
  auto wait = [&](const move& m) {
    index_t w = 0;
    for (int a = 0; a < k; ++a)
      if (m.mask & (1u << a)) w = std::max(w, end_of(a) - pos[u(a)]);
    return w;
  };
  r.steps.insert(r.steps.end(), c.begin(), c.end());
  while (i != goal) {
    const std::uint32_t high = axes_mask(false);
    const move* best = nullptr;
    index_t best_wait = 0;
    for (const move& m : moves) {
      if ((m.mask & ~high) != 0) continue;
      const index_t j = i + m.offset;
      if (!to[u(j)] || activation[u(j)] <= 0) continue;
      const index_t w = wait(m);
      if (!best) {
        best = &m;
        best_wait = w;
        continue;
      }
      const std::int32_t aj = activation[u(j)], ab = activation[u(i + best->offset)];
      // Of equal activations: less waiting, more robots, the last robots, the higher mask.
      const bool more = m.robots > best->robots, same = m.robots == best->robots;
      const bool sooner = w < best_wait, as_soon = w == best_wait;
      const bool keeps = best->mask != last && (m.mask == last || m.mask > best->mask);
      if (aj < ab || (aj == ab && (sooner || (as_soon && (more || (same && keeps)))))) {
        best = &m;
        best_wait = w;
      }
    }
    if (!best) throw logic_error("coordination: a live cell without a live successor");
    last = best->mask;
    i += best->offset;
    // As to_samples: every robot advances inside its cell while the movers reach their
    // cells' ends, then the movers cross and the others advance once more.
    for (int a = 0; a < k; ++a) {
      const index_t end = end_of(a);
      pos[u(a)] = std::min(pos[u(a)] + best_wait, end);
      if (best->mask & (1u << a)) {
        ++c[u(a)];
        pos[u(a)] = end + 1;
      } else {
        pos[u(a)] = std::min(pos[u(a)] + 1, end);
      }
    }
    if (d.axes.empty()) pos = c;
    r.steps.insert(r.steps.end(), c.begin(), c.end());
  }
  return r;
}

schedule_result to_samples(const diagram& d, const schedule_result& over_cells) {
  if (over_cells.status != outcome::found) return over_cells;
  const int k = over_cells.robots_count;
  auto u = [](auto i) { return static_cast<std::size_t>(i); };
  if (static_cast<int>(d.axes.size()) != k)
    throw logic_error("coordination: a schedule and a diagram of different robots");
  const index_t T = over_cells.length();
  // change[t * k + a]: how robot a's cell changes from row t - 1 to row t (-1, 0, +1);
  // toward[t * k + a]: the way of its next change at t or later (+1 when none), the end
  // of its cell it heads for meanwhile.
  std::vector<int> change(u(T * k), 0), toward(u((T + 1) * k), 1);
  for (index_t t = 1; t < T; ++t)
    for (int a = 0; a < k; ++a) {
      const index_t delta = over_cells.steps[u(t * k + a)] - over_cells.steps[u((t - 1) * k + a)];
      if (delta < -1 || delta > 1)
        throw logic_error("coordination: a schedule over cells that jumps");
      change[u(t * k + a)] = static_cast<int>(delta);
    }
  for (index_t t = T - 1; t >= 1; --t)
    for (int a = 0; a < k; ++a)
      toward[u(t * k + a)] =
          change[u(t * k + a)] ? change[u(t * k + a)] : toward[u((t + 1) * k + a)];
  schedule_result r = over_cells;
  r.steps.clear();
  r.backs = 0;
  std::vector<index_t> pos(u(k), 0), cell(u(k), 0);
  // The end of its cell robot a heads for: the last sample going forward, the first back.
  auto target = [&](int a, int way) {
    return way < 0 ? d.axes[u(a)].first[u(cell[u(a)])] : d.axes[u(a)].last_sample(cell[u(a)]);
  };
  // One step: the robots with crossing[a] != 0 cross into the cell that way (each at its
  // cell's end on that side), every other robot moves a sample toward the end it heads for.
  auto step = [&](const std::vector<int>& crossing, index_t t) {
    for (int a = 0; a < k; ++a) {
      if (crossing[u(a)]) {
        pos[u(a)] += crossing[u(a)];
        cell[u(a)] += crossing[u(a)];
        r.backs += crossing[u(a)] < 0;
        continue;
      }
      const index_t to = target(a, toward[u(t * k + a)]);
      if (pos[u(a)] != to) {
        r.backs += to < pos[u(a)];
        pos[u(a)] += to > pos[u(a)] ? 1 : -1;
      }
    }
    r.steps.insert(r.steps.end(), pos.begin(), pos.end());
  };
  r.steps.insert(r.steps.end(), pos.begin(), pos.end());
  const std::vector<int> none(u(k), 0);
  for (index_t t = 1; t < T; ++t) {
    const std::vector<int> crossing(change.begin() + t * k, change.begin() + (t + 1) * k);
    for (;;) {
      bool ready = true;
      for (int a = 0; a < k; ++a)
        ready = ready && (!crossing[u(a)] || pos[u(a)] == target(a, crossing[u(a)]));
      if (ready) break;
      step(none, t);
    }
    step(crossing, t);
  }
  for (;;) {
    bool done = true;
    for (int a = 0; a < k; ++a) done = done && pos[u(a)] == target(a, 1);
    if (done) break;
    step(none, T);
  }
  for (int a = 0; a < k; ++a)
    if (cell[u(a)] + 1 != d.axes[u(a)].cells())
      throw logic_error("coordination: a schedule over cells that ends short of the goal");
  return r;
}

schedule_result side_by_side(const std::vector<std::vector<int>>& groups,
                             const std::vector<schedule_result>& schedules,
                             std::span<const index_t> samples) {
  auto u = [](auto i) { return static_cast<std::size_t>(i); };
  const int k = static_cast<int>(samples.size());
  schedule_result r;
  r.robots_count = k;
  index_t T = 1;
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& s = schedules[g];
    if (s.status != outcome::found) return s;
    T = std::max(T, s.robots_count ? s.length() : samples[u(groups[g].front())]);
  }
  r.steps.assign(u(T * k), 0);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    const auto& s = schedules[g];
    const auto& robots = groups[g];
    for (index_t t = 0; t < T; ++t)
      for (std::size_t j = 0; j < robots.size(); ++j) {
        const int a = robots[j];
        r.steps[u(t * k + a)] =
            s.robots_count
                ? s.steps[u(std::min(t, s.length() - 1) * s.robots_count + static_cast<index_t>(j))]
                : std::min(t, samples[u(a)] - 1);
      }
  }
  return r;
}

} // namespace wenn::coordination
