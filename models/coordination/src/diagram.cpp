// The coordination diagram of section 4.6.3 over k paths: the pair tables, the groups of
// robots that can meet, the axes of a group's space and its diagram. The schedule through
// it is in schedule.cpp.
#include "wenn/coordination/coordination.hpp"

#include "detail.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/neighbourhood.hpp"

#include <algorithm>
#include <deque>
#include <numeric>

namespace wenn::coordination {
namespace {

using detail::pair_route;

// Rounding may only block more: distances are compared with this relative slack.
constexpr double slack = 1e-9;

geometry::polygon placed(const robot_path& p, index_t i) {
  const auto& q = p.sample(i);
  return geometry::place(p.robot(), q.position.x(), q.position.y(), q.theta);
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

} // namespace

namespace detail {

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

} // namespace detail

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

diagram diagram_frame(diagram_plan plan, int order) {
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
  return d;
}

std::vector<std::uint8_t> diagram_rows(const diagram& d, index_t first_row, index_t end_row) {
  const int k = d.grid.rank();
  auto u = [](auto i) { return static_cast<std::size_t>(i); };
  if (first_row < 0 || end_row > d.grid.dim(0) || first_row > end_row)
    throw logic_error("coordination: rows outside the diagram");
  const index_t row = d.grid.size() / d.grid.dim(0);
  // Only the pairs that block anything are looked at for every cell.
  std::vector<std::size_t> blocking;
  for (std::size_t p = 0; p < d.pairs.size(); ++p)
    if (std::find(d.pairs[p].begin(), d.pairs[p].end(), 1) != d.pairs[p].end())
      blocking.push_back(p);
  // A cell is an obstacle where any pair collides: walk every cell with its
  // coordinates (an odometer over the axes, the last fastest, as C-order).
  std::vector<std::uint8_t> occupancy(u((end_row - first_row) * row), 0);
  std::vector<index_t> c(u(k), 0);
  c[0] = first_row;
  for (std::size_t i = 0; i < occupancy.size(); ++i) {
    std::uint8_t blocked = 0;
    for (std::size_t q = 0; q < blocking.size() && !blocked; ++q) {
      const std::size_t p = blocking[q];
      const auto [a, b] = d.pair_robots[p];
      blocked = d.pairs[p][u(c[u(a)] * d.grid.dim(b) + c[u(b)])];
    }
    occupancy[i] = blocked;
    for (int a = k - 1; a >= 0; --a) {
      if (++c[u(a)] < d.grid.dim(a)) break;
      c[u(a)] = 0;
    }
  }
  return occupancy;
}

diagram build_diagram(diagram_plan plan, int order) {
  diagram d = diagram_frame(std::move(plan), order);
  d.occupancy = diagram_rows(d, 0, d.grid.dim(0));
  return d;
}

diagram build_diagram(std::span<const robot_path> paths, collision_test test, int order) {
  return build_diagram(plan_diagram(paths, test, axes_kind::fine), order);
}

} // namespace wenn::coordination
