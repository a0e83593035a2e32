#pragma once
// Splitting one probe's work over plain std::threads, for the 2-thread ceilings of
// bench_field and the scaling study (same total work on 1 and on 2 threads).
#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace bench {

/// Split [0, total) into `threads` parts and run part(begin, end) on each, the calling
/// thread taking the first; returns the parts' results in order.
template <class F>
std::vector<std::uint64_t> split_run(int threads, std::int64_t total, F part) {
  std::vector<std::uint64_t> out(static_cast<std::size_t>(threads));
  const std::int64_t per = (total + threads - 1) / threads;
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back([&, t] {
      out[static_cast<std::size_t>(t)] = part(t * per, std::min(total, (t + 1) * per));
    });
  out[0] = part(0, std::min(total, per));
  for (auto& th : pool) th.join();
  return out;
}

} // namespace bench
