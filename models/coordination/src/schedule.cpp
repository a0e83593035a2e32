// The schedule through a coordination diagram (section 4.6.3): steepest descent over the
// field's activations, the failures naming the robots, a schedule over cells turned into
// one over samples, and independent groups' schedules side by side.
#include "wenn/coordination/coordination.hpp"

#include "detail.hpp"
#include "wenn/engine/errors.hpp"

#include <algorithm>
#include <bit>
#include <set>

namespace wenn::coordination {

namespace {

using detail::pair_route;

auto u(index_t i) {
  return static_cast<std::size_t>(i);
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

// A failure naming the pairs behind it: those for which `bad` holds of the pair table
// alone (no occupancy needed, so every slab can tell).
template <class Bad>
schedule_result fail(const diagram& d, outcome o, Bad bad, const std::string& what) {
  const shape& g = d.grid;
  const int k = g.rank();
  schedule_result r;
  r.robots_count = k;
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
}

// Monotone moves: each mask m advances the robots of its bits by one cell, in
// ascending order of m; masks advancing more robots than the field's order connects
// are never taken (so 10 robots of order 1 try 10 moves a cell, not 1023).
struct move {
  std::uint32_t mask;
  index_t offset;
  int robots;
};

std::vector<move> moves_of(const diagram& d) {
  const shape& g = d.grid;
  const int k = g.rank();
  if (k > 31) throw logic_error("coordination: more than 31 robots in one space");
  // Every mask of at most d.order bits, by growing each from its highest bit.
  std::vector<std::uint32_t> masks{0};
  for (std::size_t q = 0; q < masks.size(); ++q) {
    const std::uint32_t m = masks[q];
    if (std::popcount(m) >= d.order) continue;
    for (int a = m ? 32 - std::countl_zero(m) : 0; a < k; ++a) masks.push_back(m | 1u << a);
  }
  std::sort(masks.begin(), masks.end());
  std::vector<move> moves;
  for (const std::uint32_t m : masks) {
    if (!m) continue;
    move mv{m, 0, std::popcount(m)};
    for (int a = 0; a < k; ++a)
      if (m & (1u << a)) mv.offset += g.stride(a);
    moves.push_back(mv);
  }
  return moves;
}

// The robots that can move back (low) or forward (!low) from coordinates c.
std::uint32_t axes_mask(const shape& g, const std::vector<index_t>& c, bool low) {
  std::uint32_t m = 0;
  for (int a = 0; a < g.rank(); ++a)
    if (low ? c[u(a)] > 0 : c[u(a)] + 1 < g.dim(a)) m |= 1u << a;
  return m;
}

// A slab's cells: whole rows of axis 0 owned, and the row on either side where there is
// one (a step moves axis 0 by at most 1), so that every step looked at is held.
void check(const diagram& d, const schedule_rows& s, std::size_t held) {
  const index_t N = d.grid.size(), row = N / d.grid.dim(0);
  const index_t end = s.first + static_cast<index_t>(s.occupancy.size());
  if (s.activation.size() != s.occupancy.size() || held != s.occupancy.size() || s.lo < 0 ||
      s.hi < s.lo || s.hi > N || s.lo % row || s.hi % row ||
      s.lo - s.first != (s.lo > 0 ? row : 0) || end - s.hi != (s.hi < N ? row : 0))
    throw logic_error("coordination: a slab of rows that does not fit the diagram");
}

} // namespace

std::optional<schedule_result> failure_at_ends(const diagram& d, bool start_blocked,
                                               bool goal_blocked, std::int32_t start_activation) {
  if (start_blocked)
    return fail(
        d, outcome::start_collides, [](const auto& t, index_t, index_t) { return t.front() != 0; },
        " collide at their starts");
  if (goal_blocked)
    return fail(
        d, outcome::goal_collides, [](const auto& t, index_t, index_t) { return t.back() != 0; },
        " collide at their goals");
  if (start_activation <= 0)
    return fail(
        d, outcome::blocked,
        [](const auto& t, index_t na, index_t nb) { return !pair_route(t, na, nb, false); },
        " block each other for good: along these paths no schedule keeps them apart");
  return std::nullopt;
}

schedule_result must_back_up(const diagram& d) {
  return fail(
      d, outcome::must_back_up,
      [](const auto& t, index_t na, index_t nb) { return !pair_route(t, na, nb, true); },
      " cannot pass each other with every robot moving forward along its path: one would "
      "have to move back out of another's way (coordination_back_up on)");
}

// live: reachable from the start by advancing, and able to reach the goal so; every
// live cell but the goal has a live successor, so the descent cannot stick. A cell's
// predecessors lie at most one row below it, its successors one row above: the halos.
void reach_from(const diagram& d, const schedule_rows& s, std::span<std::uint8_t> from) {
  check(d, s, from.size());
  if (s.lo == s.hi) return;
  const shape& g = d.grid;
  const auto moves = moves_of(d);
  std::vector<index_t> c(u(g.rank()));
  g.coords(s.lo, c);
  for (index_t i = s.lo; i < s.hi; ++i) {
    if (!s.occupancy[u(i - s.first)]) {
      bool ok = i == 0;
      const std::uint32_t low = axes_mask(g, c, true);
      for (std::size_t q = 0; q < moves.size() && !ok; ++q)
        ok = (moves[q].mask & ~low) == 0 && from[u(i - moves[q].offset - s.first)];
      from[u(i - s.first)] = ok;
    } else {
      from[u(i - s.first)] = 0;
    }
    for (int a = g.rank() - 1; a >= 0; --a) {
      if (++c[u(a)] < g.dim(a)) break;
      c[u(a)] = 0;
    }
  }
}

void reach_to(const diagram& d, const schedule_rows& s, std::span<const std::uint8_t> from,
              std::span<std::uint8_t> to) {
  check(d, s, from.size());
  check(d, s, to.size());
  if (s.lo == s.hi) return;
  const shape& g = d.grid;
  const index_t goal = g.size() - 1;
  const auto moves = moves_of(d);
  std::vector<index_t> c(u(g.rank()));
  g.coords(s.hi - 1, c);
  for (index_t i = s.hi - 1; i >= s.lo; --i) {
    if (!s.occupancy[u(i - s.first)] && from[u(i - s.first)]) {
      bool ok = i == goal;
      const std::uint32_t high = axes_mask(g, c, false);
      for (std::size_t q = 0; q < moves.size() && !ok; ++q)
        ok = (moves[q].mask & ~high) == 0 && to[u(i + moves[q].offset - s.first)];
      to[u(i - s.first)] = ok;
    } else {
      to[u(i - s.first)] = 0;
    }
    for (int a = g.rank() - 1; a >= 0; --a) {
      if (--c[u(a)] >= 0) break;
      c[u(a)] = g.dim(a) - 1;
    }
  }
}

descent start_descent(const diagram& d) {
  const int k = d.grid.rank();
  descent st;
  st.coords.assign(u(k), 0);
  st.pos.assign(u(k), 0);
  st.result.robots_count = k;
  st.result.steps.assign(u(k), 0);
  return st;
}

// The descent: the smallest activation among the live successors; of equals, the move
// whose robots are soonest at their cells' ends, where to_samples lets them cross
// (robots waiting there go before one that still has a long cell to drive through;
// with one cell a sample every robot is always there), then the one advancing more
// robots, then the robots that advanced last (a robot under way keeps going rather than the
// schedule switching between equal ways), then the lower offset. `pos` follows each
// robot's sample as to_samples moves it. Besides `to` and the activations, it reads only
// what `st` carries (coords, pos, last), so the next slab goes on as one loop would.
void descend(const diagram& d, const schedule_rows& s, std::span<const std::uint8_t> to,
             descent& st) {
  check(d, s, to.size());
  const shape& g = d.grid;
  const int k = g.rank();
  const index_t goal = g.size() - 1;
  const auto moves = moves_of(d);
  auto& c = st.coords;
  auto& pos = st.pos;
  auto end_of = [&](int a) {
    return d.axes.empty() ? pos[u(a)] : d.axes[u(a)].last_sample(c[u(a)]);
  };
  auto wait = [&](const move& m) {
    index_t w = 0;
    for (int a = 0; a < k; ++a)
      if (m.mask & (1u << a)) w = std::max(w, end_of(a) - pos[u(a)]);
    return w;
  };
  auto act = [&](index_t j) { return s.activation[u(j - s.first)]; };
  while (st.cell != goal && s.lo <= st.cell && st.cell < s.hi) {
    const index_t i = st.cell;
    const std::uint32_t high = axes_mask(g, c, false);
    const move* best = nullptr;
    index_t best_wait = 0;
    for (const move& m : moves) {
      if ((m.mask & ~high) != 0) continue;
      const index_t j = i + m.offset;
      if (!to[u(j - s.first)] || act(j) <= 0) continue;
      const index_t w = wait(m);
      if (!best) {
        best = &m;
        best_wait = w;
        continue;
      }
      const std::int32_t aj = act(j), ab = act(i + best->offset);
      // Of equal activations: less waiting, more robots, the last robots, the higher mask.
      const bool more = m.robots > best->robots, same = m.robots == best->robots;
      const bool sooner = w < best_wait, as_soon = w == best_wait;
      const bool keeps = best->mask != st.last && (m.mask == st.last || m.mask > best->mask);
      if (aj < ab || (aj == ab && (sooner || (as_soon && (more || (same && keeps)))))) {
        best = &m;
        best_wait = w;
      }
    }
    if (!best) throw logic_error("coordination: a live cell without a live successor");
    st.last = best->mask;
    st.cell += best->offset;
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
    st.result.steps.insert(st.result.steps.end(), c.begin(), c.end());
  }
}

// Only a route on which some robot moves back along its path out of another's way:
// the field's own gradient, every move of its neighbourhood (each robot of a move one
// cell forward or back). The activation is the number of steps to the goal over that
// neighbourhood, so a neighbour one less always exists and the descent ends there.
void descend_backing_up(const diagram& d, const schedule_rows& s, descent& st) {
  check(d, s, s.occupancy.size());
  const shape& g = d.grid;
  const int k = g.rank();
  const index_t goal = g.size() - 1;
  struct signed_move {
    index_t offset;
    std::uint32_t mask, back; ///< the robots that move, and which of them go back
  };
  std::vector<signed_move> all;
  for (const move& m : moves_of(d))
    for (std::uint32_t b = m.mask;; b = (b - 1) & m.mask) {
      signed_move sm{0, m.mask, b};
      for (int a = 0; a < k; ++a)
        if (m.mask & (1u << a)) sm.offset += (b & (1u << a) ? -1 : 1) * g.stride(a);
      all.push_back(sm);
      if (b == 0) break;
    }
  auto& c = st.coords;
  auto act = [&](index_t j) { return s.activation[u(j - s.first)]; };
  while (st.cell != goal && s.lo <= st.cell && st.cell < s.hi) {
    const index_t i = st.cell;
    const std::uint32_t high = axes_mask(g, c, false), low = axes_mask(g, c, true);
    const signed_move* best = nullptr;
    for (const signed_move& m : all) {
      // Forward robots need a cell ahead, backward ones a cell behind.
      if (((m.mask & ~m.back) & ~high) != 0 || (m.back & ~low) != 0) continue;
      const std::int32_t aj = act(i + m.offset);
      if (aj <= 0 || aj >= act(i)) continue;
      // The smallest activation; of equals, fewer robots going back, then more forward.
      if (!best) {
        best = &m;
        continue;
      }
      const std::int32_t ab = act(i + best->offset);
      const int mb = std::popcount(m.back), bb = std::popcount(best->back);
      const int mf = std::popcount(m.mask) - mb, bf = std::popcount(best->mask) - bb;
      if (aj < ab || (aj == ab && (mb < bb || (mb == bb && mf > bf)))) best = &m;
    }
    if (!best) throw logic_error("coordination: an active cell without a lower neighbour");
    st.cell += best->offset;
    for (int a = 0; a < k; ++a)
      if (best->mask & (1u << a)) c[u(a)] += best->back & (1u << a) ? -1 : 1;
    st.result.backs += std::popcount(best->back);
    st.result.steps.insert(st.result.steps.end(), c.begin(), c.end());
  }
}

// Section 4.6.3's schedule as the slab-wise steps above over one slab of every row: one
// implementation for one process and for MPI ranks.
schedule_result schedule(const diagram& d, std::span<const std::int32_t> activation, bool back_up) {
  const index_t N = d.grid.size();
  if (static_cast<index_t>(activation.size()) != N || static_cast<index_t>(d.occupancy.size()) != N)
    throw logic_error("coordination: activations and diagram differ in size");
  const index_t goal = N - 1;
  if (auto f = failure_at_ends(d, d.occupancy[0], d.occupancy[u(goal)], activation[0])) return *f;
  const schedule_rows s{0, 0, N, d.occupancy, activation};
  std::vector<std::uint8_t> from(u(N), 0), to(u(N), 0);
  reach_from(d, s, from);
  reach_to(d, s, from, to);
  if (!to[0] && !back_up) return must_back_up(d);
  descent st = start_descent(d);
  if (to[0])
    descend(d, s, to, st);
  else
    descend_backing_up(d, s, st);
  return std::move(st.result);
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
