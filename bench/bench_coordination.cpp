// The coordination space (section 4.6.3) against the number of robots: k robots on a
// ring, each driving straight across it through the middle at its own angle, so every
// pair meets there; each path has n samples (n^k cells). Build = the pair tables and
// every cell of the diagram; solve = the WENN field over it (event stepper, 2 threads)
// and the schedule. Counters: cells, neighbours a neuron, bytes a cell (the estimate
// `wenn plan` refuses by).
#include "wenn/coordination/coordination.hpp"
#include "wenn/engine/execution.hpp"
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/sapf/setup.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

namespace {

using namespace wenn;

std::vector<coordination::robot_path> ring(int k, int samples) {
  const geometry::polygon square = {{.5, -.5}, {.5, .5}, {-.5, .5}, {-.5, -.5}};
  std::vector<coordination::robot_path> paths;
  const double radius = 6;
  for (int a = 0; a < k; ++a) {
    const double t = std::numbers::pi * a / k; // half a turn: no two paths the same line
    const double rows[6] = {-radius * std::cos(t), -radius * std::sin(t), t,
                            radius * std::cos(t),  radius * std::sin(t),  t};
    paths.push_back(coordination::robot_path::from_rows(rows, square, 2 * radius / (samples - 1)));
  }
  return paths;
}

void args(benchmark::internal::Benchmark* b) {
  // n samples a path: about 10^5 to 10^6 cells for every k.
  b->Args({2, 400})->Args({3, 80})->Args({4, 24})->Args({5, 14})->Unit(benchmark::kMillisecond);
}

void counters(benchmark::State& state, const coordination::diagram& d) {
  const int k = d.grid.rank();
  const int slots = static_cast<int>(neighbourhood(d.grid, d.order).size());
  state.counters["cells"] = static_cast<double>(d.grid.size());
  state.counters["neighbours"] = slots;
  // activation + sweep copy 8, inputs 2, weights, occupancy + marks 2, log 8, diagram
  // and the schedule's reachability 3 (tools/wenn/memory.hpp, coordinate.cpp).
  state.counters["bytes_per_cell"] = 8 + 2 + slots + 2 + 8 + 3;
  state.counters["robots"] = k;
}

void BM_Build(benchmark::State& state) {
  const auto paths = ring(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  coordination::diagram d;
  for (auto _ : state) {
    d = coordination::build_diagram(paths, coordination::collision_test::circles);
    benchmark::DoNotOptimize(d.occupancy.data());
  }
  counters(state, d);
}
BENCHMARK(BM_Build)->Apply(args);

void BM_Solve(benchmark::State& state) {
  const auto paths = ring(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const auto d = coordination::build_diagram(paths, coordination::collision_test::circles);
  const execution_context ctx(2);
  run_options opt;
  opt.mode = stepper_mode::event;
  index_t steps = 0;
  for (auto _ : state) {
    sapf::sapf_field f(d.grid, d.order);
    sapf::map_cspace(f, d.occupancy, d.grid.size() - 1);
    run(f, ctx, opt);
    const auto s = coordination::schedule(d, f.activation());
    if (s.status != coordination::outcome::found) state.SkipWithError(s.why.c_str());
    steps = s.length();
  }
  counters(state, d);
  state.counters["makespan"] = static_cast<double>(steps - 1);
}
BENCHMARK(BM_Solve)->Apply(args);

} // namespace

BENCHMARK_MAIN();
