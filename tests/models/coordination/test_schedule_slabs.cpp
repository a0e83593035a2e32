// The coordination schedule (section 4.6.3) in steps over slabs of rows, as wenn plan's
// MPI ranks run it, against schedule() over the whole diagram: random diagrams, random
// slabs, every field of the results equal.
#include "random_diagrams.hpp"
#include "wenn/coordination/coordination.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/sapf/setup.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>

namespace wenn {
namespace {

using coordination::outcome;
auto u(index_t i) {
  return static_cast<std::size_t>(i);
}

std::vector<std::int32_t> field_of(const coordination::diagram& d, const execution_context& ctx) {
  sapf::sapf_field f(d.grid, d.order);
  sapf::map_cspace(f, d.occupancy, d.grid.size() - 1);
  run(f, ctx, run_options{});
  return {f.activation().begin(), f.activation().end()};
}

// A rank's slab: its owned rows [lo, hi) (cells), and the row either side where there is
// one, its own occupancy rows made by diagram_rows.
struct slab {
  index_t first = 0, lo = 0, hi = 0;
  std::vector<std::uint8_t> occupancy, from, to;
  std::vector<std::int32_t> activation;
  coordination::schedule_rows view() const { return {first, lo, hi, occupancy, activation}; }
  bool owns(index_t i) const { return lo <= i && i < hi; }
  std::uint8_t& from_at(index_t i) { return from[u(i - first)]; }
  std::uint8_t& to_at(index_t i) { return to[u(i - first)]; }
};

// Copies row [at, at + row) of one slab's array into another's (a halo row passed on).
void pass_row(slab& src, slab& dst, index_t at, index_t row, std::uint8_t& (slab::*arr)(index_t)) {
  for (index_t i = at; i < at + row; ++i) (dst.*arr)(i) = (src.*arr)(i);
}

// The slabs over these row bounds: as the ranks hold them.
std::vector<slab> make_slabs(const coordination::diagram& frame, const std::vector<index_t>& bounds,
                             std::span<const std::int32_t> activation) {
  const index_t rows = frame.grid.dim(0), row = frame.grid.size() / rows;
  std::vector<slab> slabs;
  for (std::size_t j = 0; j + 1 < bounds.size(); ++j) {
    slab s;
    const index_t r0 = bounds[j] > 0 ? bounds[j] - 1 : 0;
    const index_t r1 = bounds[j + 1] < rows ? bounds[j + 1] + 1 : rows;
    s.first = r0 * row;
    s.lo = bounds[j] * row;
    s.hi = bounds[j + 1] * row;
    s.occupancy = coordination::diagram_rows(frame, r0, r1);
    s.activation.assign(activation.begin() + s.first, activation.begin() + r1 * row);
    s.from.assign(s.occupancy.size(), 0);
    s.to.assign(s.occupancy.size(), 0);
    slabs.push_back(std::move(s));
  }
  return slabs;
}

// Every slab's `from` and `to`, each slab passing its rows on in a chain as the ranks do:
// from upward (a slab's last owned row, or the row it was given when it owns none, into
// the next one's low halo), to downward.
void reach(const coordination::diagram& frame, std::vector<slab>& slabs) {
  const index_t row = frame.grid.size() / frame.grid.dim(0);
  for (std::size_t j = 0; j < slabs.size(); ++j) {
    if (j > 0 && slabs[j].lo > 0)
      pass_row(slabs[j - 1], slabs[j], slabs[j].lo - row, row, &slab::from_at);
    coordination::reach_from(frame, slabs[j].view(), slabs[j].from);
  }
  for (std::size_t j = slabs.size(); j-- > 0;) {
    if (j + 1 < slabs.size() && slabs[j].hi < frame.grid.size())
      pass_row(slabs[j + 1], slabs[j], slabs[j].hi, row, &slab::to_at);
    coordination::reach_to(frame, slabs[j].view(), slabs[j].from, slabs[j].to);
  }
}

slab& owner(std::vector<slab>& slabs, index_t i) {
  for (slab& s : slabs)
    if (s.owns(i)) return s;
  throw logic_error("test: a cell no slab owns");
}

// schedule() as the ranks compute it: the decisions from the owners' values, then the
// descent handed from the slab that owns its cell to the next.
// `handed`: how often the descent went on in another slab, `down` of them to a lower one.
coordination::schedule_result slab_schedule(const coordination::diagram& frame,
                                            std::vector<slab>& slabs, bool back_up, int& handed,
                                            int& down) {
  const index_t goal = frame.grid.size() - 1;
  slab &start = owner(slabs, 0), &end = owner(slabs, goal);
  if (auto f = coordination::failure_at_ends(frame, start.occupancy[u(0 - start.first)],
                                             end.occupancy[u(goal - end.first)],
                                             start.activation[u(0 - start.first)]))
    return *f;
  const bool monotone = start.to_at(0) != 0;
  if (!monotone && !back_up) return coordination::must_back_up(frame);
  coordination::descent st = coordination::start_descent(frame);
  // Each hand-off takes at least one step, and a schedule has fewer steps than
  // activation levels (back_up) or cells (monotone).
  const slab* before = nullptr;
  for (index_t hands = 0; st.cell != goal; ++hands) {
    if (hands > 4 * frame.grid.size()) throw logic_error("test: the descent does not end");
    slab& s = owner(slabs, st.cell);
    if (before) {
      ++handed;
      down += s.lo < before->lo;
    }
    before = &s;
    if (monotone)
      coordination::descend(frame, s.view(), s.to, st);
    else
      coordination::descend_backing_up(frame, s.view(), st);
  }
  return std::move(st.result);
}

TEST(ScheduleSlabs, RandomDiagramsOverRandomSlabsScheduleAsTheWholeDiagram) {
  std::mt19937_64 rng(20261222);
  const execution_context ctx(1);
  std::map<std::string, int> seen; // how many cases of each kind, to check they all occur
  int cases = 0;
  for (int n = 0; n < 1000; ++n) {
    const int k = std::uniform_int_distribution<int>(2, 4)(rng);
    const int order = std::uniform_int_distribution<int>(1, coordination::field_order(k))(rng);
    auto plan = test::random_plan(k, rng);
    const auto frame_plan = plan;
    auto d = coordination::build_diagram(std::move(plan), order);
    auto frame = coordination::diagram_frame(frame_plan, order);
    ASSERT_TRUE(frame.occupancy.empty());
    if (n % 3 == 0) { // a group's diagram: robots named by the scenario's numbers
      d.names.assign({7, 3, 12, 5});
      d.names.resize(u(k));
      frame.names = d.names;
    }
    if (n % 11 == 0) { // hand-made diagrams have no axes
      d.axes.clear();
      frame.axes.clear();
    }
    const index_t rows = d.grid.dim(0), row = d.grid.size() / rows;
    std::uniform_int_distribution<index_t> any_row(0, rows);
    {
      // A slab's own rows are the whole occupancy's.
      index_t r0 = any_row(rng), r1 = any_row(rng);
      if (r0 > r1) std::swap(r0, r1);
      const auto part = coordination::diagram_rows(frame, r0, r1);
      ASSERT_TRUE(std::equal(part.begin(), part.end(), d.occupancy.begin() + r0 * row,
                             d.occupancy.begin() + r1 * row))
          << n;
    }
    const auto act = field_of(d, ctx);
    for (int slabbing = 0; slabbing < 3; ++slabbing) {
      std::vector<index_t> bounds{0, rows};
      const int S = std::uniform_int_distribution<int>(1, 6)(rng);
      for (int j = 1; j < S; ++j) bounds.push_back(any_row(rng)); // empty slabs allowed
      std::sort(bounds.begin(), bounds.end());
      auto slabs = make_slabs(frame, bounds, act);
      reach(frame, slabs);
      for (const bool back_up : {false, true}) {
        const auto want = coordination::schedule(d, act, back_up);
        int handed = 0, down = 0;
        const auto got = slab_schedule(frame, slabs, back_up, handed, down);
        const std::string where = "diagram " + std::to_string(n) + ", " + std::to_string(S) +
                                  " slabs, back_up " + std::to_string(back_up);
        ASSERT_EQ(static_cast<int>(got.status), static_cast<int>(want.status)) << where;
        ASSERT_EQ(got.robots, want.robots) << where;
        ASSERT_EQ(got.why, want.why) << where;
        ASSERT_EQ(got.steps, want.steps) << where;
        ASSERT_EQ(got.backs, want.backs) << where;
        ASSERT_EQ(got.robots_count, want.robots_count) << where;
        ++cases;
        if (handed) ++seen[want.backs ? "handed, backing up" : "handed"];
        if (down) ++seen["handed down"];
        if (slabbing || back_up) continue;
        const auto backed = coordination::schedule(d, act, true);
        ++seen[want.status == outcome::found ? "found"
               : want.status == outcome::must_back_up
                   ? (backed.status == outcome::found ? "backs up" : "must back up, none")
               : want.status == outcome::start_collides ? "start collides"
               : want.status == outcome::goal_collides  ? "goal collides"
                                                        : "blocked"];
      }
    }
  }
  // Every kind of result occurred, some of them often.
  for (const char* kind : {"found", "backs up", "start collides", "goal collides", "blocked",
                           "handed", "handed, backing up", "handed down"})
    EXPECT_GE(seen[kind], 5) << kind;
  EXPECT_EQ(seen["must back up, none"], 0); // the field reaches the start: backing up finds it
  EXPECT_EQ(cases, 6000);
  std::string summary;
  for (const auto& [kind, count] : seen) summary += kind + ": " + std::to_string(count) + "; ";
  RecordProperty("kinds", summary);
  std::printf("%d cases; %s\n", cases, summary.c_str());
}

TEST(ScheduleSlabs, ASlabWithoutItsHaloRowIsRefused) {
  coordination::diagram_plan plan;
  plan.axes = {coordination::axis_cells::fine(3), coordination::axis_cells::fine(2)};
  plan.pairs = {std::vector<std::uint8_t>(6, 0)};
  plan.pair_robots = {{0, 1}};
  const auto frame = coordination::diagram_frame(plan);
  // Row 1 owned (cells 2 and 3) needs rows 0 and 2 held.
  const auto occupancy = coordination::diagram_rows(frame, 1, 3);
  const std::vector<std::int32_t> activation(occupancy.size(), 1);
  std::vector<std::uint8_t> from(occupancy.size(), 0);
  const coordination::schedule_rows no_low{2, 2, 4, occupancy, activation};
  EXPECT_THROW(coordination::reach_from(frame, no_low, from), logic_error);
  const auto held = coordination::diagram_rows(frame, 0, 3);
  const std::vector<std::int32_t> held_activation(held.size(), 1);
  std::vector<std::uint8_t> held_from(held.size(), 0);
  const coordination::schedule_rows whole{0, 2, 4, held, held_activation};
  EXPECT_NO_THROW(coordination::reach_from(frame, whole, held_from));
}

} // namespace
} // namespace wenn
