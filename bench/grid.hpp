#pragma once
// The benchmark C-space shared by bench_field and bench_memory: a 1024 x 1024 grid,
// 30% random obstacles (std::mt19937_64(1)), the goal at the free cell nearest the
// centre that lies in the big connected component. Also the plain BFS that is the
// floor of the event stepper.
#include <cstddef>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <vector>

namespace bench {

inline constexpr std::int64_t side = 1024;
inline constexpr std::int64_t cells = side * side;
inline constexpr double obstacle_density = 0.3;

/// Plain queue BFS over a rows x cols byte grid (1 = obstacle, C-order) from goal,
/// 4-neighbours with bounds checks. dist gets -1 for unreachable cells; q is the FIFO
/// (vector + head index) and keeps its capacity between calls. Returns the number of
/// reached cells.
inline std::int64_t bfs_grid(const std::uint8_t* occ, std::int32_t* dist,
                             std::vector<std::int64_t>& q, std::int64_t rows, std::int64_t cols,
                             std::int64_t goal) {
  for (std::int64_t i = 0; i < rows * cols; ++i) dist[i] = -1;
  q.clear();
  q.push_back(goal);
  dist[goal] = 0;
  std::size_t head = 0;
  while (head < q.size()) {
    const std::int64_t i = q[head++];
    const std::int64_t y = i / cols;
    const std::int64_t x = i - y * cols;
    const std::int32_t nd = dist[i] + 1;
    auto visit = [&](std::int64_t j) {
      if (!occ[j] && dist[j] < 0) {
        dist[j] = nd;
        q.push_back(j);
      }
    };
    if (y > 0) visit(i - cols);
    if (x > 0) visit(i - 1);
    if (x < cols - 1) visit(i + 1);
    if (y < rows - 1) visit(i + cols);
  }
  return static_cast<std::int64_t>(q.size());
}

/// bfs_grid on the 1024 x 1024 benchmark grid; inlined with constant sides, so its
/// coordinates cost a shift.
inline std::int64_t plain_bfs(const std::uint8_t* occ, std::int32_t* dist,
                              std::vector<std::int64_t>& q, std::int64_t goal) {
  return bfs_grid(occ, dist, q, side, side, goal);
}

struct grid {
  std::vector<std::uint8_t> occupancy; ///< 1 = obstacle, C-order
  std::int64_t goal = -1;
  std::int64_t free = 0;      ///< free cells
  std::int64_t reachable = 0; ///< free cells connected to the goal (the goal included)
  std::int32_t max_dist = 0;  ///< largest BFS distance from the goal
};

inline grid make_grid() {
  grid g;
  g.occupancy.resize(static_cast<std::size_t>(cells));
  std::mt19937_64 rng(1);
  for (auto& o : g.occupancy) {
    // 53 random bits -> [0, 1), independent of the library's distributions.
    const double u = static_cast<double>(rng() >> 11) * 0x1p-53;
    o = u < obstacle_density ? 1 : 0;
  }
  for (auto o : g.occupancy) g.free += o ? 0 : 1;
  std::vector<std::int32_t> dist(static_cast<std::size_t>(cells));
  std::vector<std::int64_t> q;
  q.reserve(static_cast<std::size_t>(cells));
  // Free cells around the centre in growing square rings; the first whose component
  // holds at least half the free cells.
  const std::int64_t c = side / 2;
  for (std::int64_t r = 0; r < side / 2 && g.goal < 0; ++r)
    for (std::int64_t y = c - r; y <= c + r && g.goal < 0; ++y)
      for (std::int64_t x = c - r; x <= c + r && g.goal < 0; ++x) {
        if (y != c - r && y != c + r && x != c - r && x != c + r) continue;
        const std::int64_t i = y * side + x;
        if (g.occupancy[static_cast<std::size_t>(i)]) continue;
        const std::int64_t n = plain_bfs(g.occupancy.data(), dist.data(), q, i);
        if (2 * n >= g.free) {
          g.goal = i;
          g.reachable = n;
          for (auto d : dist) g.max_dist = d > g.max_dist ? d : g.max_dist;
        }
      }
  if (g.goal < 0) throw std::runtime_error("no goal in a big component");
  return g;
}

} // namespace bench
