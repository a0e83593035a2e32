// Micro-benchmarks of the two steppers on one 1024 x 1024 SAPF field (bench/grid.hpp),
// against a plain BFS (the floor of the event stepper) and two probes of what 2 threads
// can give on this machine at this moment (compute-bound and memory-streaming work).
// See bench/README.md for the command and the results.
//
// Timing: each iteration of BM_event / BM_sweep is map_cspace + run(), both timed
// (map_cspace resets the field, which run() needs; BM_map_cspace measures it alone).
// The counters are computed from our own wall clock around the iteration body, which
// is what UseRealTime() reports too.
#include "grid.hpp"
#include "threads.hpp"

#include "wenn/engine/execution.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/sapf/setup.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdint>
#include <numeric>
#include <string>
#include <thread>
#include <vector>

namespace {

using clock_type = std::chrono::steady_clock;

const bench::grid& the_grid() {
  static const bench::grid g = bench::make_grid();
  return g;
}

/// The BFS distances of the grid, for checking the steppers' final activations.
const std::vector<std::int32_t>& reference_dist() {
  static const std::vector<std::int32_t> d = [] {
    std::vector<std::int32_t> dist(static_cast<std::size_t>(bench::cells));
    std::vector<std::int64_t> q;
    q.reserve(static_cast<std::size_t>(bench::cells));
    bench::plain_bfs(the_grid().occupancy.data(), dist.data(), q, the_grid().goal);
    return dist;
  }();
  return d;
}

/// SAPF activations are the BFS distance + 1 on reachable cells and 0 elsewhere.
bool matches_bfs(const wenn::sapf::sapf_field& f) {
  const auto x = f.activation();
  const auto& d = reference_dist();
  for (std::size_t i = 0; i < d.size(); ++i)
    if (x[i] != (d[i] < 0 ? 0 : d[i] + 1)) return false;
  return true;
}

double seconds(clock_type::duration d) {
  return std::chrono::duration<double>(d).count();
}

void grid_counters(benchmark::State& state, double total_s) {
  const auto& g = the_grid();
  const double it = static_cast<double>(state.iterations());
  state.counters["ns_per_neuron"] = total_s * 1e9 / (it * static_cast<double>(bench::cells));
  state.counters["ns_per_reachable"] = total_s * 1e9 / (it * static_cast<double>(g.reachable));
}

void run_stepper(benchmark::State& state, wenn::stepper_mode mode) {
  const auto& g = the_grid();
  const int threads = static_cast<int>(state.range(0));
  const wenn::execution_context ctx(threads);
  wenn::sapf::sapf_field f(wenn::shape({bench::side, bench::side}), 1);
  wenn::run_options opt;
  opt.mode = mode;
  wenn::run_result r;
  double total_s = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    wenn::sapf::map_cspace(f, g.occupancy, g.goal);
    r = wenn::run(f, ctx, opt);
    benchmark::DoNotOptimize(f.activation().data());
    benchmark::ClobberMemory();
    total_s += seconds(clock_type::now() - t0);
  }
  if (r.status != wenn::run_status::equilibrium || r.active != g.reachable ||
      r.wavefronts != g.max_dist + 1 || !matches_bfs(f)) {
    state.SkipWithError("stepper result differs from the plain BFS");
    return;
  }
  const double it = static_cast<double>(state.iterations());
  grid_counters(state, total_s);
  state.counters["cycles"] = static_cast<double>(r.cycles_run);
  state.counters["updates"] = static_cast<double>(r.neuron_updates);
  state.counters["ns_per_update"] = total_s * 1e9 / (it * static_cast<double>(r.neuron_updates));
  state.counters["updates_per_s"] = it * static_cast<double>(r.neuron_updates) / total_s;
}

void BM_event(benchmark::State& state) {
  run_stepper(state, wenn::stepper_mode::event);
}
void BM_sweep(benchmark::State& state) {
  run_stepper(state, wenn::stepper_mode::sweep);
}

/// map_cspace alone: the part of BM_event / BM_sweep that is not run().
void BM_map_cspace(benchmark::State& state) {
  const auto& g = the_grid();
  wenn::sapf::sapf_field f(wenn::shape({bench::side, bench::side}), 1);
  double total_s = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    wenn::sapf::map_cspace(f, g.occupancy, g.goal);
    benchmark::DoNotOptimize(f.excitatory().data());
    benchmark::ClobberMemory();
    total_s += seconds(clock_type::now() - t0);
  }
  grid_counters(state, total_s);
}

/// The floor: a plain queue BFS over the byte grid (dist reset included, queue capacity
/// kept between iterations as the field is).
void BM_bfs(benchmark::State& state) {
  const auto& g = the_grid();
  std::vector<std::int32_t> dist(static_cast<std::size_t>(bench::cells));
  std::vector<std::int64_t> q;
  q.reserve(static_cast<std::size_t>(bench::cells));
  std::int64_t n = 0;
  double total_s = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    n = bench::plain_bfs(g.occupancy.data(), dist.data(), q, g.goal);
    benchmark::DoNotOptimize(dist.data());
    benchmark::ClobberMemory();
    total_s += seconds(clock_type::now() - t0);
  }
  if (n != g.reachable || dist != reference_dist()) {
    state.SkipWithError("BFS result changed");
    return;
  }
  grid_counters(state, total_s);
}

// ---------------------------------------------------------------------------------------
// Ceiling probes: the same total work on 1 thread, or split in halves over the calling
// thread and one std::thread (as the engine's TBB arena, where the caller works too).

using bench::split_run;

/// Iterations of the xorshift loop: about 50-60 ms on one core of the benchmark machine.
constexpr std::int64_t compute_iters = std::int64_t{1} << 25;

[[gnu::noinline]] std::uint64_t xorshift_loop(std::uint64_t x, std::int64_t n) {
  x |= 1;
  for (std::int64_t i = 0; i < n; ++i) {
    x ^= x << 13;
    x ^= x >> 7;
    x ^= x << 17;
  }
  return x;
}

void BM_ceiling_compute(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  double total_s = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    auto r = split_run(threads, compute_iters, [](std::int64_t b, std::int64_t e) {
      return xorshift_loop(static_cast<std::uint64_t>(b) + 0x9e3779b97f4a7c15ULL, e - b);
    });
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
    total_s += seconds(clock_type::now() - t0);
  }
  state.counters["ns_per_iter"] =
      total_s * 1e9 /
      (static_cast<double>(state.iterations()) * static_cast<double>(compute_iters));
}

constexpr std::int64_t stream_words = (std::int64_t{256} << 20) / 8; // 256 MiB of uint64

const std::vector<std::uint64_t>& stream_array() {
  static const std::vector<std::uint64_t> a = [] {
    std::vector<std::uint64_t> v(static_cast<std::size_t>(stream_words));
    std::iota(v.begin(), v.end(), std::uint64_t{1});
    return v;
  }();
  return a;
}

[[gnu::noinline]] std::uint64_t sum_range(const std::uint64_t* p, std::int64_t n) {
  std::uint64_t s = 0;
  for (std::int64_t i = 0; i < n; ++i) s += p[i];
  return s;
}

void BM_ceiling_stream(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  const std::uint64_t* p = stream_array().data();
  double total_s = 0;
  for (auto _ : state) {
    const auto t0 = clock_type::now();
    auto r = split_run(threads, stream_words,
                       [p](std::int64_t b, std::int64_t e) { return sum_range(p + b, e - b); });
    benchmark::DoNotOptimize(r.data());
    benchmark::ClobberMemory();
    total_s += seconds(clock_type::now() - t0);
  }
  state.counters["GB_per_s"] = static_cast<double>(state.iterations()) *
                               static_cast<double>(stream_words) * 8 / total_s * 1e-9;
}

// ---------------------------------------------------------------------------------------
// Paired probes. On a shared machine the separate benchmarks above sample different
// moments (one BM_sweep repetition lasts 10-20 s, one ceiling repetition 60 ms), so a
// ratio of their medians mixes quiet and busy moments. These measure both sides of a
// ratio back to back in every iteration, order reversed on every other iteration, and
// report the ratio of the summed times.

/// Full sweep runs on 1 vs 2 threads (as BM_sweep; a cycle budget would not do: the
/// cost of an update depends on the field's state), bracketed by the compute ceiling
/// 1 vs 2 threads at about 1 s per side.
void BM_paired_sweep_vs_ceiling(benchmark::State& state) {
  constexpr std::int64_t iters = 16 * compute_iters;
  const auto& g = the_grid();
  const wenn::execution_context ctx1(1), ctx2(2);
  wenn::sapf::sapf_field f(wenn::shape({bench::side, bench::side}), 1);
  wenn::run_options opt;
  opt.mode = wenn::stepper_mode::sweep;
  bool ok = true;
  wenn::index_t updates_per_run = 0;
  auto sweep = [&](const wenn::execution_context& ctx) {
    const auto t0 = clock_type::now();
    wenn::sapf::map_cspace(f, g.occupancy, g.goal);
    const auto r = wenn::run(f, ctx, opt);
    benchmark::DoNotOptimize(f.activation().data());
    benchmark::ClobberMemory();
    const double s = seconds(clock_type::now() - t0);
    ok = ok && r.status == wenn::run_status::equilibrium && r.active == g.reachable;
    updates_per_run = r.neuron_updates;
    return s;
  };
  auto compute = [&](int threads) {
    const auto t0 = clock_type::now();
    auto r = split_run(threads, iters, [](std::int64_t b, std::int64_t e) {
      return xorshift_loop(static_cast<std::uint64_t>(b) + 0x9e3779b97f4a7c15ULL, e - b);
    });
    benchmark::DoNotOptimize(r.data());
    return seconds(clock_type::now() - t0);
  };
  static bool flip = false; // kept across repetitions, which run one iteration each
  double s1 = 0, s2 = 0, c1 = 0, c2 = 0;
  for (auto _ : state) {
    if (!flip) {
      c1 += compute(1);
      s1 += sweep(ctx1);
      s2 += sweep(ctx2);
      c2 += compute(2);
    } else {
      c2 += compute(2);
      s2 += sweep(ctx2);
      s1 += sweep(ctx1);
      c1 += compute(1);
    }
    flip = !flip;
  }
  if (!ok) {
    state.SkipWithError("sweep result differs from the plain BFS");
    return;
  }
  const double updates =
      static_cast<double>(state.iterations()) * static_cast<double>(updates_per_run);
  state.counters["sweep_ns_per_update_1t"] = s1 * 1e9 / updates;
  state.counters["sweep_ns_per_update_2t"] = s2 * 1e9 / updates;
  state.counters["sweep_speedup"] = s1 / s2;
  state.counters["ceiling_speedup"] = c1 / c2;
  state.counters["fraction_of_ceiling"] = (s1 / s2) / (c1 / c2);
}

/// Event stepper (1 thread) vs the plain BFS, back to back.
void BM_paired_event_vs_bfs(benchmark::State& state) {
  const auto& g = the_grid();
  const wenn::execution_context ctx(1);
  wenn::sapf::sapf_field f(wenn::shape({bench::side, bench::side}), 1);
  wenn::run_options opt;
  opt.mode = wenn::stepper_mode::event;
  std::vector<std::int32_t> dist(static_cast<std::size_t>(bench::cells));
  std::vector<std::int64_t> q;
  q.reserve(static_cast<std::size_t>(bench::cells));
  auto event = [&] {
    const auto t0 = clock_type::now();
    wenn::sapf::map_cspace(f, g.occupancy, g.goal);
    const auto r = wenn::run(f, ctx, opt);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(f.activation().data());
    benchmark::ClobberMemory();
    return seconds(clock_type::now() - t0);
  };
  auto bfs = [&] {
    const auto t0 = clock_type::now();
    const auto n = bench::plain_bfs(g.occupancy.data(), dist.data(), q, g.goal);
    benchmark::DoNotOptimize(n);
    benchmark::DoNotOptimize(dist.data());
    benchmark::ClobberMemory();
    return seconds(clock_type::now() - t0);
  };
  double te = 0, tb = 0;
  bool flip = false;
  for (auto _ : state) {
    if (!flip) {
      tb += bfs();
      te += event();
    } else {
      te += event();
      tb += bfs();
    }
    flip = !flip;
  }
  const double it = static_cast<double>(state.iterations());
  state.counters["event_ns_per_neuron"] = te * 1e9 / (it * static_cast<double>(bench::cells));
  state.counters["bfs_ns_per_neuron"] = tb * 1e9 / (it * static_cast<double>(bench::cells));
  state.counters["event_over_bfs"] = te / tb;
}

} // namespace

BENCHMARK(BM_ceiling_compute)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ceiling_stream)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_bfs)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_map_cspace)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_event)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(
    benchmark::kMillisecond);
BENCHMARK(BM_sweep)->ArgName("threads")->Arg(1)->Arg(2)->UseRealTime()->Unit(
    benchmark::kMillisecond);
BENCHMARK(BM_paired_sweep_vs_ceiling)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_paired_event_vs_bfs)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
