// `wenn simulate --map FILE --goal X Y [--start X Y] [--mode sweep|event] [--threads N]
//  [--neighbourhood K] [--compress none|lz4] --out RUN.h5`: one SAPF field over an image
// map, every wavefront logged to the run file, and a short summary.
#include "commands.hpp"
#include "progress.hpp"

#include "wenn/maps/map_io.hpp"
#include "wenn/tools/outputs.hpp"
#include "wenn/tools/simulate.hpp"

#include <cstdio>
#include <numeric>
#include <optional>
#include <vector>

#ifdef WENN_MPI
#include "wenn/tools/simulate_mpi.hpp"
#endif

namespace wenn::cli {
namespace {

// What the summary says of a run, made by one process or by every rank together.
struct run_summary {
  std::int64_t width = 0, height = 0, neurons = 0, free = 0;
  const field_meta* meta = nullptr;
  int threads = 1;
  int ranks = 1;
  const std::vector<index_t>* bounds = nullptr; ///< the ranks' slabs (ranks > 1)
  run_result result;
  std::int64_t start_activation = 0; ///< when the run had a start
  double field_s = 0, total_s = 0;
};

// The summary on stdout (on `printing` only, rank 0 over ranks), and the exit code.
int report(const simulate_args& a, const run_summary& s, bool printing) {
  const run_result& r = s.result;
  if (r.status == run_status::cancelled) {
    if (printing)
      std::fprintf(stderr, "\nwenn: interrupted after %lld wavefronts; no run file written\n",
                   static_cast<long long>(r.wavefronts));
    return exit_interrupted;
  }
  if (!printing) return exit_ok;
  std::string ranks;
  if (s.ranks > 1) ranks = std::to_string(s.ranks) + " ranks of ";
  std::printf("wenn simulate: %s, %lld x %lld, neighbourhood %s, %s stepper, %s%d thread%s\n",
              a.map.c_str(), static_cast<long long>(s.width), static_cast<long long>(s.height),
              s.meta->neighbourhood.c_str(), s.meta->mode.c_str(), ranks.c_str(), s.threads,
              s.threads == 1 ? "" : "s");
  std::printf("  neurons      %lld (%lld free)\n", static_cast<long long>(s.neurons),
              static_cast<long long>(s.free));
  if (s.bounds) {
    std::string slabs;
    for (std::size_t p = 0; p + 1 < s.bounds->size(); ++p)
      slabs += (p ? ", " : "") + std::to_string((*s.bounds)[p]) + "-" +
               std::to_string((*s.bounds)[p + 1] - 1);
    std::printf("  slabs        columns %s\n", slabs.c_str());
  }
  std::printf("  cycles       %lld wavefronts; equilibrium in cycle %lld; %lld neurons active\n",
              static_cast<long long>(r.wavefronts), static_cast<long long>(r.cycles_run),
              static_cast<long long>(r.active));
  if (!a.start.empty()) {
    if (s.start_activation > 0)
      std::printf("  start        (%lld, %lld) reached, activation %lld\n",
                  static_cast<long long>(a.start[0]), static_cast<long long>(a.start[1]),
                  static_cast<long long>(s.start_activation));
    else
      std::printf("  start        (%lld, %lld) not reached: no path from the goal\n",
                  static_cast<long long>(a.start[0]), static_cast<long long>(a.start[1]));
  }
  std::printf("  wall time    %.3f s field, %.3f s with the run file\n", s.field_s, s.total_s);
  std::printf("  updates      %lld neuron updates, %.3g per second\n",
              static_cast<long long>(r.neuron_updates),
              s.field_s > 0 ? static_cast<double>(r.neuron_updates) / s.field_s : 0.0);
  std::printf("  run file     %s\n", a.out.c_str());
  return exit_ok;
}

#ifdef WENN_MPI
// The field over every rank (tools/simulate_mpi.hpp); rank 0 prints the summary, which
// says what one process's would, and the ranks' slabs.
int simulate_over_ranks(const simulate_args& a, tools::simulation_request& rq) {
  const mpi::communicator comm;
  const bool printing = comm.rank() == 0;
  // Each rank reads the columns its slab holds, with their halos (maps::read_map_strip):
  // its memory is its share of the map, not the map.
  std::vector<std::pair<std::int64_t, std::int64_t>> named{{a.goal[0], a.goal[1]}};
  if (!a.start.empty()) named.emplace_back(a.start[0], a.start[1]);
  tools::slab_occupancy occ;
  maps::map_strip strip;
  // Every rank reads the file: one that cannot (a machine without it) says so itself.
  tools::agree(
      comm, [](const std::exception& e) { return exit_code_of(e); },
      [&] {
        strip = maps::read_map_strip(a.map, named, [&](const std::vector<std::int64_t>& free) {
          occ.free_per_row = free;
          // The columns alone decide the slabs: a shape of the column count does.
          const shape columns({static_cast<index_t>(free.size()), 1});
          const auto bounds = tools::slab_bounds(columns, rq.mode, free, comm.size());
          const auto [lo, hi] = tools::held_rows(columns, bounds, comm.rank());
          return std::pair<std::int64_t, std::int64_t>{lo, hi};
        });
      });
  rq.grid = shape({strip.width, strip.height});
  occ.first_row = strip.first_column;
  occ.rows = std::move(strip.cells);
  for (const auto b : strip.probes) occ.named.push_back(b == 1 ? 1 : 0);
  progress_line progress(
      std::accumulate(occ.free_per_row.begin(), occ.free_per_row.end(), index_t{0}));
  const auto sim = tools::simulate_slabs(
      rq, &occ, comm,
      // Every rank: each checks its own interruption and its own stop points (tests).
      [&](const cycle_report& r) { return progress.update(r.wavefronts, r.active); },
      [](const std::exception& e) { return exit_code_of(e); });
  run_summary sum;
  sum.width = strip.width;
  sum.height = strip.height;
  sum.neurons = rq.grid.size();
  sum.free = sim->free_neurons;
  sum.meta = &sim->meta;
  sum.threads = sim->threads;
  sum.ranks = comm.size();
  sum.bounds = &sim->bounds;
  sum.result = sim->result;
  sum.start_activation = sim->start_activation;
  sum.field_s = sim->field_seconds;
  sum.total_s = sim->total_seconds;
  return report(a, sum, printing);
}
#endif

} // namespace

int simulate(const simulate_args& a, const std::string& command_line) {
  tools::refuse_writing_over({"--out", a.out}, {{"--map", a.map}});
  // The request but for the map, which one process reads whole and a rank in part.
  tools::simulation_request rq;
  rq.goal = a.goal;
  if (!a.start.empty()) rq.start = a.start;
  rq.neighbourhood = a.neighbourhood;
  rq.mode = parse_stepper_mode(a.mode).value(); // CLI11 checked it
  rq.threads = a.threads;
  rq.out = a.out;
  rq.file_options.compression = parse_wavefront_compression(a.compress).value(); // CLI11 checked it
  rq.command_line = command_line;
  rq.source = a.map;
  rq.max_memory = {a.max_memory, "--max-memory"};
#ifdef WENN_MPI
  if (world_size() > 1) return simulate_over_ranks(a, rq);
#endif
  const maps::occupancy_grid grid = maps::read_map(a.map);
  // Pixel (x, y) is neuron x * height + y: the map's columns are the first axis.
  rq.grid = shape({grid.width, grid.height});
  rq.occupancy = grid.cells;
  rq.runner = run_with_progress;
  const auto sim = tools::simulate(rq);
  run_summary sum;
  sum.width = grid.width;
  sum.height = grid.height;
  sum.neurons = sim->field.size();
  sum.free = sim->free_neurons;
  sum.meta = &sim->meta;
  sum.threads = sim->threads;
  sum.result = sim->result;
  if (sim->start)
    sum.start_activation = sim->field.activation()[static_cast<std::size_t>(*sim->start)];
  sum.field_s = sim->field_seconds;
  sum.total_s = sim->total_seconds;
  return report(a, sum, true);
}

} // namespace wenn::cli
