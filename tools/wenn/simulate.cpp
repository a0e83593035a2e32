// `wenn simulate --map FILE --goal X Y [--start X Y] [--mode sweep|event] [--threads N]
//  [--neighbourhood K] --out RUN.h5`: one SAPF field over an image map, every wavefront
// logged to the run file, and a short summary.
#include "commands.hpp"
#include "memory.hpp"
#include "progress.hpp"

#include "wenn/engine/run.hpp"
#include "wenn/engine/run_file.hpp"
#include "wenn/maps/map_io.hpp"
#include "wenn/sapf/setup.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <vector>

namespace wenn::cli {
namespace {

struct simulate_args {
  std::string map;
  std::vector<std::int64_t> goal;
  std::vector<std::int64_t> start;
  std::string mode = "sweep";
  int threads = 0;
  int neighbourhood = 1;
  std::string out;
  std::string max_memory;
};

// A goal or start must be a free cell of the map.
index_t cell_of(const maps::occupancy_grid& g, const std::vector<std::int64_t>& xy,
                const std::string& map, const char* what) {
  const auto x = xy[0], y = xy[1];
  if (x < 0 || y < 0 || x >= g.width || y >= g.height)
    throw input_error(map + ": " + what + " (" + std::to_string(x) + ", " + std::to_string(y) +
                      ") is off the map, expected 0 <= X < " + std::to_string(g.width) +
                      " and 0 <= Y < " + std::to_string(g.height));
  if (g.blocked(x, y))
    throw input_error(map + ": " + what + " (" + std::to_string(x) + ", " + std::to_string(y) +
                      ") is on an obstacle, expected a free cell");
  return x * g.height + y;
}

int simulate(const simulate_args& a, const std::string& command_line) {
  const maps::occupancy_grid grid = maps::read_map(a.map);
  const index_t goal = cell_of(grid, a.goal, a.map, "goal");
  std::optional<index_t> start;
  if (!a.start.empty()) start = cell_of(grid, a.start, a.map, "start");

  check_memory(a.map, static_cast<double>(grid.cells.size()),
               field_bytes_per_cell(neighbourhood_slots(2, a.neighbourhood)), a.max_memory);
  sapf::sapf_field f(shape({grid.width, grid.height}), a.neighbourhood);
  sapf::map_cspace(f, grid.cells, goal);
  const execution_context ctx(a.threads);
  const stepper_mode mode = parse_stepper_mode(a.mode).value(); // CLI11 checked it

  // World units are pixels, pixel (x, y) covering [x, x+1) x [y, y+1): the unit cells
  // make_field_meta gives.
  field_meta meta = make_field_meta(f.grid_shape(), a.neighbourhood, std::string(to_string(mode)),
                                    ctx.threads(), goal, "x,y");
  if (start) meta.start = a.start;

  const index_t free_neurons = free_cells(grid.cells);

  run_file_writer writer(a.out, command_line);
  auto& fw = writer.begin_field("map", meta, grid.cells);
  run_options opt;
  opt.mode = mode;
  opt.sink = &fw;

  const auto t0 = std::chrono::steady_clock::now();
  const run_result r = run_with_progress(f, ctx, opt, free_neurons);
  const auto t1 = std::chrono::steady_clock::now();
  if (r.status == run_status::cancelled) {
    std::fprintf(stderr, "\nwenn: interrupted after %lld wavefronts; no run file written\n",
                 static_cast<long long>(r.wavefronts));
    return exit_interrupted;
  }
  finish_field(fw, f);
  writer.commit();
  const auto t2 = std::chrono::steady_clock::now();

  const double field_s = std::chrono::duration<double>(t1 - t0).count();
  const double total_s = std::chrono::duration<double>(t2 - t0).count();
  std::printf("wenn simulate: %s, %lld x %lld, neighbourhood %s, %s stepper, %d thread%s\n",
              a.map.c_str(), static_cast<long long>(grid.width),
              static_cast<long long>(grid.height), meta.neighbourhood.c_str(), meta.mode.c_str(),
              ctx.threads(), ctx.threads() == 1 ? "" : "s");
  std::printf("  neurons      %lld (%lld free)\n", static_cast<long long>(f.size()),
              static_cast<long long>(free_neurons));
  std::printf("  cycles       %lld wavefronts; equilibrium in cycle %lld; %lld neurons active\n",
              static_cast<long long>(r.wavefronts), static_cast<long long>(r.cycles_run),
              static_cast<long long>(r.active));
  if (start) {
    const auto xs = f.activation()[static_cast<std::size_t>(*start)];
    if (xs > 0)
      std::printf("  start        (%lld, %lld) reached, activation %d\n",
                  static_cast<long long>(a.start[0]), static_cast<long long>(a.start[1]), xs);
    else
      std::printf("  start        (%lld, %lld) not reached: no path from the goal\n",
                  static_cast<long long>(a.start[0]), static_cast<long long>(a.start[1]));
  }
  std::printf("  wall time    %.3f s field, %.3f s with the run file\n", field_s, total_s);
  std::printf("  updates      %lld neuron updates, %.3g per second\n",
              static_cast<long long>(r.neuron_updates),
              field_s > 0 ? static_cast<double>(r.neuron_updates) / field_s : 0.0);
  std::printf("  run file     %s\n", a.out.c_str());
  return exit_ok;
}

} // namespace

command add_simulate(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<simulate_args>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Run one WENN field over an image map and log every wavefront");
  sub->add_option("--map", args->map, "PGM (P2/P5) or Moving AI .map file")->required();
  sub->add_option("--goal", args->goal, "goal cell: X (column) Y (row from the top), from 0")
      ->required()
      ->expected(2);
  sub->add_option("--start", args->start,
                  "start cell X Y: the summary says whether the wave reached it")
      ->expected(2);
  add_stepper_options(sub, args->mode, args->threads);
  sub->add_option("--neighbourhood", args->neighbourhood,
                  "K: every k-neighbour with k <= K (1 or 2)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  sub->add_option("--out", args->out, "run file to write (HDF5)")->required();
  add_memory_option(sub, args->max_memory);
  return [args, command_line] { return simulate(*args, command_line); };
}

} // namespace wenn::cli
