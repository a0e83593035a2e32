// Tests for detail::block_partition, the event stepper's split of a cycle's search:
// on random grids of rank 2 to 5 (fixed seeds), periodic axes or not, neighbourhood
// orders 1 and 2, and random wavefronts (BFS layers, as the stepper sees them, and
// random sets), the blocks tile the wavefront, their own stretches are disjoint and
// ascending, and every neighbour a block meets outside its own stretch lies in one of
// its two seams unless a periodic axis wraps it there, so the join the stepper makes
// is ascending.
#include "wenn/engine/detail/block_partition.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/shape.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace {

using wenn::index_t;
using wenn::neighbourhood;
using wenn::shape;
using wenn::detail::block_partition;

struct random_grid {
  shape sh;
  int order;
  std::string what;
};

random_grid make_grid(std::mt19937_64& rng, int rank) {
  // About 2 000 to 80 000 neurons: wavefronts long enough for several blocks.
  const double target = std::uniform_real_distribution<double>(2000, 80000)(rng);
  const double side = std::pow(target, 1.0 / rank);
  std::vector<index_t> dims;
  std::vector<bool> periodic;
  std::ostringstream what;
  what << "dims";
  for (int a = 0; a < rank; ++a) {
    const double f = std::uniform_real_distribution<double>(0.5, 1.6)(rng);
    dims.push_back(std::max<index_t>(3, static_cast<index_t>(side * f)));
    periodic.push_back(std::uniform_int_distribution<int>(0, 3)(rng) == 0);
    what << ' ' << dims.back() << (periodic.back() ? "p" : "");
  }
  const int order = std::uniform_int_distribution<int>(1, 2)(rng);
  what << " K=" << order;
  return {shape(dims, periodic), order, what.str()};
}

// Every neighbour of neuron i, in slot order (-1 for none off a border).
std::vector<index_t> neighbours_of(const shape& sh, const neighbourhood& hood, index_t i) {
  std::vector<index_t> c(static_cast<std::size_t>(sh.rank()));
  sh.coords(i, c);
  std::vector<index_t> out(static_cast<std::size_t>(hood.size()));
  hood.neighbours(sh, c, i, out.data());
  return out;
}

// The hop-count layer d of a BFS from a random source: the shape a wavefront has.
std::vector<index_t> bfs_layer(std::mt19937_64& rng, const shape& sh, const neighbourhood& hood) {
  const index_t n = sh.size();
  std::vector<int> dist(static_cast<std::size_t>(n), -1);
  const index_t source = std::uniform_int_distribution<index_t>(0, n - 1)(rng);
  std::vector<index_t> queue{source};
  dist[static_cast<std::size_t>(source)] = 0;
  for (std::size_t h = 0; h < queue.size(); ++h)
    for (const index_t j : neighbours_of(sh, hood, queue[h]))
      if (j >= 0 && dist[static_cast<std::size_t>(j)] < 0) {
        dist[static_cast<std::size_t>(j)] = dist[static_cast<std::size_t>(queue[h])] + 1;
        queue.push_back(j);
      }
  const int far = dist[static_cast<std::size_t>(queue.back())];
  const int d = std::uniform_int_distribution<int>(0, far)(rng);
  std::vector<index_t> layer;
  for (index_t i = 0; i < n; ++i)
    if (dist[static_cast<std::size_t>(i)] == d) layer.push_back(i);
  return layer;
}

std::vector<index_t> random_set(std::mt19937_64& rng, index_t n) {
  const double p = std::uniform_real_distribution<double>(0.001, 0.5)(rng);
  std::bernoulli_distribution in(p);
  std::vector<index_t> out;
  for (index_t i = 0; i < n; ++i)
    if (in(rng)) out.push_back(i);
  return out;
}

bool in_range(index_t j, index_t lo, index_t hi) {
  return j >= lo && j < hi;
}

// The checks on one partition of wave; returns whether it had more than one block.
bool check_partition(const shape& sh, const neighbourhood& hood, const std::vector<index_t>& wave,
                     std::size_t threads) {
  index_t reach = 0;
  for (const index_t d : hood.deltas()) reach = std::max(reach, d < 0 ? -d : d);
  block_partition p;
  p.plan(wave, threads, reach);
  const std::size_t blocks = p.blocks();
  const std::size_t m = wave.size();

  // How many blocks: one for short wavefronts or one thread, never more than threads,
  // and none whose wavefront spans less than 8 reach on average.
  EXPECT_GE(blocks, 1u);
  EXPECT_LE(blocks, std::max<std::size_t>(1, threads));
  if (m < block_partition::parallel_from || threads < 2) {
    EXPECT_EQ(blocks, 1u);
  }
  if (blocks > 1) {
    EXPECT_LE(blocks, m / (block_partition::parallel_from / 2));
    EXPECT_GE((wave.back() - wave.front()) / static_cast<index_t>(blocks), 8 * reach);
  }

  // The blocks tile the wavefront's positions, none empty when there are several.
  EXPECT_EQ(p.first(0), 0u);
  EXPECT_EQ(p.last(blocks - 1), m);
  for (std::size_t b = 0; b + 1 < blocks; ++b) EXPECT_EQ(p.last(b), p.first(b + 1));
  if (blocks > 1) {
    for (std::size_t b = 0; b < blocks; ++b) EXPECT_LT(p.first(b), p.last(b));
  }

  // Own stretches: the first reaches below every neuron and the last above, the others
  // start and end reach inside their wavefront's first neuron and the next block's; so
  // they are ascending and disjoint, 2 reach apart (the seam).
  EXPECT_LT(p.own_lo(0), -reach);
  EXPECT_GT(p.own_hi(blocks - 1), sh.size() + reach);
  for (std::size_t b = 1; b < blocks; ++b) {
    const index_t bound = wave[p.first(b)];
    EXPECT_EQ(p.own_lo(b), bound + reach);
    EXPECT_EQ(p.own_hi(b - 1), bound - reach);
    EXPECT_LE(p.own_hi(b - 1), p.own_lo(b));
  }

  // What the search does: each block claims the neighbours in its own stretch and
  // hands the others to the serial pass, which takes those nobody claimed.
  std::vector<int> owner(static_cast<std::size_t>(sh.size()), -1);
  std::vector<std::vector<index_t>> claimed(blocks);
  std::vector<index_t> left;
  std::size_t wrapped = 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    const index_t lo = p.own_lo(b), hi = p.own_hi(b);
    for (std::size_t r = p.first(b); r < p.last(b); ++r) {
      const index_t i = wave[r];
      for (const index_t j : neighbours_of(sh, hood, i)) {
        if (j < 0) continue;
        const bool wraps = (j > i ? j - i : i - j) > reach;
        wrapped += wraps ? 1 : 0;
        if (in_range(j, lo, hi)) {
          // Only block b may write j: no other block's stretch holds it.
          int& o = owner[static_cast<std::size_t>(j)];
          EXPECT_TRUE(o == -1 || o == static_cast<int>(b))
              << "neuron " << j << " in the stretches of blocks " << o << " and " << b;
          o = static_cast<int>(b);
          claimed[b].push_back(j);
          continue;
        }
        left.push_back(j);
        if (wraps) continue;
        // Without a wrap, a neighbour outside the own stretch lies in the seam below
        // block b or the one above it, never in another block's stretch.
        const bool below = b > 0 && in_range(j, p.own_hi(b - 1), lo);
        const bool above = b + 1 < blocks && in_range(j, hi, p.own_lo(b + 1));
        EXPECT_TRUE(below || above)
            << "neuron " << j << " from block " << b << " outside its seams";
      }
    }
  }
  if (!std::any_of(sh.periodic_flags().begin(), sh.periodic_flags().end(),
                   [](bool f) { return f; })) {
    EXPECT_EQ(wrapped, 0u);
  }

  // The join as the stepper makes it: the seam neurons below block b's stretch, then
  // block b's, and so on; ascending wherever no neighbour wrapped.
  std::vector<index_t> seam;
  for (const index_t j : left)
    if (owner[static_cast<std::size_t>(j)] < 0) seam.push_back(j);
  std::sort(seam.begin(), seam.end());
  seam.erase(std::unique(seam.begin(), seam.end()), seam.end());
  std::vector<index_t> joined;
  auto q = seam.begin();
  std::size_t all = seam.size();
  for (std::size_t b = 0; b < blocks; ++b) {
    auto& c = claimed[b];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    all += c.size();
    for (; q != seam.end() && *q < p.own_lo(b); ++q) joined.push_back(*q);
    joined.insert(joined.end(), c.begin(), c.end());
  }
  joined.insert(joined.end(), q, seam.end());
  EXPECT_EQ(joined.size(), all);
  if (wrapped == 0) {
    EXPECT_TRUE(std::is_sorted(joined.begin(), joined.end()));
    EXPECT_EQ(std::adjacent_find(joined.begin(), joined.end()), joined.end());
  }
  return blocks > 1;
}

TEST(block_partition, random_grids_and_wavefronts) {
  std::mt19937_64 rng(20261222);
  int split = 0, split_periodic = 0;
  const int cases = 80;
  for (int k = 0; k < cases; ++k) {
    const int rank = 2 + k % 4;
    random_grid g = make_grid(rng, rank);
    const neighbourhood hood(g.sh, g.order);
    const bool periodic = std::any_of(g.sh.periodic_flags().begin(), g.sh.periodic_flags().end(),
                                      [](bool f) { return f; });
    for (const bool layer : {true, false}) {
      const std::vector<index_t> wave =
          layer ? bfs_layer(rng, g.sh, hood) : random_set(rng, g.sh.size());
      const std::size_t threads = std::uniform_int_distribution<std::size_t>(1, 8)(rng);
      std::ostringstream trace;
      trace << g.what << (layer ? " BFS layer" : " random set") << " of " << wave.size() << ", "
            << threads << " threads";
      SCOPED_TRACE(trace.str());
      const bool several = check_partition(g.sh, hood, wave, threads);
      split += several ? 1 : 0;
      split_periodic += several && periodic ? 1 : 0;
      if (testing::Test::HasFailure()) return;
    }
  }
  // The cases must reach the interesting part: several blocks, also with wraps.
  EXPECT_GE(split, cases / 4);
  EXPECT_GE(split_periodic, 10);
}

TEST(block_partition, short_or_serial_wavefronts_are_one_block) {
  const shape sh({64, 64});
  const neighbourhood hood(sh, 1);
  std::vector<index_t> wave;
  for (index_t i = 0; i < static_cast<index_t>(block_partition::parallel_from) - 1; ++i)
    wave.push_back(3 * i);
  check_partition(sh, hood, wave, 4);
  block_partition p;
  p.plan(wave, 4, 64);
  EXPECT_EQ(p.blocks(), 1u);
  wave.push_back(3 * static_cast<index_t>(wave.size()));
  p.plan(wave, 1, 64);
  EXPECT_EQ(p.blocks(), 1u);
  p.plan(wave, 4, 64);
  EXPECT_EQ(p.blocks(), 2u); // 768 neurons: two blocks of 384
  p.plan({}, 4, 64);
  EXPECT_EQ(p.blocks(), 1u);
  EXPECT_EQ(p.first(0), 0u);
  EXPECT_EQ(p.last(0), 0u);
}

} // namespace
