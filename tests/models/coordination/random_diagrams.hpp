#pragma once
// Random coordination diagrams for tests (fixed seeds by the caller): the schedule in
// slabs of rows in one process (test_schedule_slabs.cpp) and over MPI ranks
// (tests/mpi/schedule_case.cpp) against schedule() over the whole diagram.
#include "wenn/coordination/coordination.hpp"

#include <random>

namespace wenn::test {

inline std::size_t random_index(index_t i) {
  return static_cast<std::size_t>(i);
}

// One axis: `cells` cells, each one sample (fine) or 1..3 samples (random cuts).
inline coordination::axis_cells random_axis(index_t cells, bool fine, std::mt19937_64& rng) {
  if (fine) return coordination::axis_cells::fine(cells);
  std::uniform_int_distribution<index_t> length(1, 3);
  coordination::axis_cells ax;
  ax.first = {0};
  for (index_t c = 0; c < cells; ++c) ax.first.push_back(ax.first.back() + length(rng));
  return ax;
}

// k robots' axes of 1..12 cells (axis 0 often of 1 or 2 rows, some axes of 1 cell) and
// random pair tables of one density, their starts and goals mostly left free so that
// the descent, not only the failures at the ends, is exercised.
inline coordination::diagram_plan random_plan(int k, std::mt19937_64& rng) {
  std::uniform_int_distribution<index_t> cells(1, 12), few(1, 2);
  std::uniform_int_distribution<int> coin(0, 7);
  std::vector<index_t> dims;
  do {
    dims.clear();
    for (int a = 0; a < k; ++a) dims.push_back(a == 0 && coin(rng) < 2 ? few(rng) : cells(rng));
    for (int a = 1; a < k; ++a)
      if (coin(rng) == 0) dims[random_index(a)] = 1;
    index_t n = 1;
    for (index_t c : dims) n *= c;
    if (n <= 3000) break; // keeps the fields small: hundreds of cases in well under a second
  } while (true);
  coordination::diagram_plan plan;
  const bool fine = coin(rng) < 4;
  for (int a = 0; a < k; ++a) plan.axes.push_back(random_axis(dims[random_index(a)], fine, rng));
  const double densities[] = {0, 0.05, 0.1, 0.2, 0.3, 0.45};
  std::bernoulli_distribution blocks(densities[std::uniform_int_distribution<int>(0, 5)(rng)]);
  const bool free_ends = coin(rng) < 6;
  for (int a = 0; a < k; ++a)
    for (int b = a + 1; b < k; ++b) {
      std::vector<std::uint8_t> t(random_index(dims[random_index(a)] * dims[random_index(b)]));
      for (auto& x : t) x = blocks(rng);
      if (free_ends) t.front() = t.back() = 0;
      plan.pairs.push_back(std::move(t));
      plan.pair_robots.emplace_back(a, b);
    }
  return plan;
}

} // namespace wenn::test
