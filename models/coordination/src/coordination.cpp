// The coordination diagram of section 4.6.3 over k paths, and the schedule through it.
#include "wenn/coordination/coordination.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <deque>
#include <set>

namespace wenn::coordination {
namespace {

// Rounding may only block more: distances are compared with this relative slack.
constexpr double slack = 1e-9;

geometry::polygon placed(const robot_path& p, index_t i) {
  const auto& q = p.sample(i);
  return geometry::place(p.robot(), q.position.x(), q.position.y(), q.theta);
}

std::string names(const std::vector<int>& robots) {
  std::string s;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    if (i) s += i + 1 == robots.size() ? " and " : ", ";
    s += robot_name(robots[i]);
  }
  return s;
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
  const index_t na = a.size(), nb = b.size();
  std::vector<std::uint8_t> t(static_cast<std::size_t>(na * nb), 0);
  const double ra = geometry::reach(a.robot()), rb = geometry::reach(b.robot());
  // Within half a sample of sample i, the reference point is within reference_step / 2
  // of its place at i, and every point of the robot within point_step / 2.
  const double circle_gap = ra + rb + (a.reference_step() + b.reference_step()) / 2;
  const double polygon_gap = (a.point_step() + b.point_step()) / 2;
  std::vector<geometry::polygon> pb;
  if (test == collision_test::polygons)
    for (index_t j = 0; j < nb; ++j) pb.push_back(placed(b, j));
  for (index_t i = 0; i < na; ++i) {
    const auto& qa = a.sample(i);
    geometry::polygon pa;
    if (test == collision_test::polygons) pa = placed(a, i);
    for (index_t j = 0; j < nb; ++j) {
      const double d = (qa.position - b.sample(j).position).norm();
      // The bounding circles of section 4.6.3, grown by the travel within the boxes.
      bool blocked = d <= circle_gap * (1 + slack);
      if (blocked && test == collision_test::polygons) {
        const double gap = geometry::distance(pa, pb[static_cast<std::size_t>(j)]);
        blocked = gap <= polygon_gap + slack * (1 + circle_gap);
      }
      t[static_cast<std::size_t>(i * nb + j)] = blocked ? 1 : 0;
    }
  }
  return t;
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

diagram build_diagram(std::span<const robot_path> paths, collision_test test, int order) {
  const int k = static_cast<int>(paths.size());
  if (k < 2) throw logic_error("coordination: needs at least two robots");
  std::vector<index_t> dims;
  for (const auto& p : paths) dims.push_back(p.size());
  diagram d;
  d.grid = shape(dims);
  d.order = order > 0 ? std::min(order, field_order(k)) : field_order(k);
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      d.pairs.push_back(
          pair_table(paths[static_cast<std::size_t>(a)], paths[static_cast<std::size_t>(b)], test));
      d.pair_robots.emplace_back(a, b);
    }
  // A cell is an obstacle where any pair collides: walk every cell with its
  // coordinates (an odometer over the axes, the last fastest, as C-order).
  d.occupancy.assign(static_cast<std::size_t>(d.grid.size()), 0);
  std::vector<index_t> c(static_cast<std::size_t>(k), 0);
  for (index_t i = 0; i < d.grid.size(); ++i) {
    std::uint8_t blocked = 0;
    for (std::size_t p = 0; p < d.pairs.size() && !blocked; ++p) {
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

schedule_result schedule(const diagram& d, std::span<const std::int32_t> activation) {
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
    r.why = names(r.robots) + what + (together ? " (no single pair alone: all together)" : "");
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

  // Monotone offsets: each mask m advances the robots of its bits by one sample.
  // Masks advancing more robots than the field's order connects are never taken.
  const int masks = 1 << k;
  std::vector<index_t> off(static_cast<std::size_t>(masks), 0);
  std::vector<std::uint8_t> allowed(static_cast<std::size_t>(masks), 0);
  for (int m = 1; m < masks; ++m) {
    for (int a = 0; a < k; ++a)
      if (m & (1 << a)) off[static_cast<std::size_t>(m)] += g.stride(a);
    allowed[static_cast<std::size_t>(m)] = std::popcount(static_cast<unsigned>(m)) <= d.order;
  }
  // live: reachable from the start by advancing, and able to reach the goal so; every
  // live cell but the goal has a live successor, so the descent below cannot stick.
  std::vector<std::uint8_t> from(u(N), 0), to(u(N), 0);
  std::vector<index_t> c(static_cast<std::size_t>(k), 0);
  auto axes_mask = [&](bool low) {
    int m = 0;
    for (int a = 0; a < k; ++a)
      if (low ? c[u(a)] > 0 : c[u(a)] + 1 < g.dim(a)) m |= 1 << a;
    return m;
  };
  for (index_t i = 0; i < N; ++i) {
    if (!d.occupancy[u(i)]) {
      bool ok = i == 0;
      const int low = axes_mask(true);
      for (int m = 1; m < masks && !ok; ++m)
        ok = allowed[u(m)] && (m & ~low) == 0 && from[u(i - off[u(m)])];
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
      const int high = axes_mask(false);
      for (int m = 1; m < masks && !ok; ++m)
        ok = allowed[u(m)] && (m & ~high) == 0 && to[u(i + off[u(m)])];
      to[u(i)] = ok;
    }
    for (int a = k - 1; a >= 0; --a) {
      if (--c[u(a)] >= 0) break;
      c[u(a)] = g.dim(a) - 1;
    }
  }
  if (!to[0])
    return fail(
        outcome::must_back_up,
        [](const auto& t, index_t na, index_t nb) { return !pair_route(t, na, nb, true); },
        " cannot pass each other with every robot moving forward along its path: one would "
        "have to move back out of another's way, which path coordination does not do");

  // The descent: the smallest activation among the live successors; of equals, the one
  // advancing more robots, then the robots that advanced last (a robot under way keeps
  // going rather than the schedule switching between equal ways), then the lower offset.
  index_t i = 0;
  int last = 0;
  std::fill(c.begin(), c.end(), 0);
  r.steps.insert(r.steps.end(), c.begin(), c.end());
  while (i != goal) {
    const int high = axes_mask(false);
    int best = 0;
    for (int m = 1; m < masks; ++m) {
      if (!allowed[u(m)] || (m & ~high) != 0) continue;
      const index_t j = i + off[u(m)];
      if (!to[u(j)] || activation[u(j)] <= 0) continue;
      if (best == 0) {
        best = m;
        continue;
      }
      const std::int32_t aj = activation[u(j)], ab = activation[u(i + off[u(best)])];
      const int pm = std::popcount(static_cast<unsigned>(m)),
                pb = std::popcount(static_cast<unsigned>(best));
      if (aj < ab ||
          (aj == ab && (pm > pb || (pm == pb && best != last && (m == last || m > best)))))
        best = m;
    }
    last = best;
    if (best == 0) throw logic_error("coordination: a live cell without a live successor");
    i += off[u(best)];
    for (int a = 0; a < k; ++a)
      if (best & (1 << a)) ++c[u(a)];
    r.steps.insert(r.steps.end(), c.begin(), c.end());
  }
  return r;
}

} // namespace wenn::coordination
