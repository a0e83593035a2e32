// Peak memory per neuron of one stepper, measured in a fresh process:
//   bench_memory field|event|sweep|bfs [threads]
// Builds the benchmark grid (bench/grid.hpp), resets the kernel's peak-RSS mark
// (/proc/self/clear_refs, "5"), then allocates and runs only the named thing and prints
// (VmHWM after - VmRSS before) / N. The 1 B/neuron occupancy grid is input and exists
// before the mark, so it is not counted (for bfs it is the whole of its grid state).
//   field  construct the SAPF field and map_cspace: the field's own state
//   event  field + run(event)
//   sweep  field + run(sweep)
//   bfs    int32 distance array + int64 FIFO, as BM_bfs (queue not reserved: grows)
#include "grid.hpp"
#include "rss.hpp"

#include "wenn/engine/execution.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/sapf/setup.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

namespace {

using bench::reset_peak;
using bench::status_bytes;

} // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_memory field|event|sweep|bfs [threads]\n";
    return 2;
  }
  const std::string mode = argv[1];
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  if (mode != "field" && mode != "event" && mode != "sweep" && mode != "bfs") {
    std::cerr << "unknown mode " << mode << "\n";
    return 2;
  }
  const bench::grid g = bench::make_grid();
  // The context (TBB arena, worker threads) is not per-neuron state: made before the mark.
  const wenn::execution_context ctx(threads);
  if (!reset_peak()) {
    std::cerr << "cannot reset the peak RSS (/proc/self/clear_refs)\n";
    return 1;
  }
  const long long before = status_bytes("VmRSS");
  if (status_bytes("VmHWM") > before + (1 << 20)) {
    std::cerr << "peak RSS was not reset\n";
    return 1;
  }

  long long extra = 0; // wavefront statistics, printed below
  long long cycles = 0;
  if (mode == "bfs") {
    std::vector<std::int32_t> dist(static_cast<std::size_t>(bench::cells));
    std::vector<std::int64_t> q;
    bench::plain_bfs(g.occupancy.data(), dist.data(), q, g.goal);
    extra = static_cast<long long>(q.capacity());
  } else {
    wenn::sapf::sapf_field f(wenn::shape({bench::side, bench::side}), 1);
    wenn::sapf::map_cspace(f, g.occupancy, g.goal);
    if (mode != "field") {
      wenn::run_options opt;
      opt.mode = mode == "event" ? wenn::stepper_mode::event : wenn::stepper_mode::sweep;
      opt.on_cycle = [&](const wenn::cycle_report& c) {
        extra = std::max<long long>(extra, c.wavefront_size);
        return true;
      };
      const auto r = wenn::run(f, ctx, opt);
      cycles = r.cycles_run;
      if (r.active != g.reachable) {
        std::cerr << "wrong result\n";
        return 1;
      }
    }
  }
  const long long peak = status_bytes("VmHWM");
  const double per = static_cast<double>(peak - before) / static_cast<double>(bench::cells);
  std::printf("%s threads=%d N=%lld reachable=%lld rss_before=%lld peak=%lld delta=%lld "
              "bytes_per_neuron=%.2f",
              mode.c_str(), threads, static_cast<long long>(bench::cells),
              static_cast<long long>(g.reachable), before, peak, peak - before, per);
  if (mode == "bfs") std::printf(" queue_capacity=%lld", extra);
  if (mode == "event" || mode == "sweep")
    std::printf(" cycles=%lld max_wavefront=%lld", cycles, extra);
  std::printf("\n");
  return 0;
}
