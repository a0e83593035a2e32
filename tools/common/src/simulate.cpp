#include "wenn/tools/simulate.hpp"

#include "wenn/tools/memory.hpp"

#include <chrono>

namespace wenn::tools {

std::string coords_text(std::span<const std::int64_t> c) {
  std::string s = "(";
  for (std::size_t a = 0; a < c.size(); ++a) {
    if (a) s += ", ";
    s += std::to_string(c[a]);
  }
  s += ')';
  return s;
}

void reserved_log::reserve(index_t n, index_t field_neurons) {
  narrow_ = narrow_wavefront_indices(field_neurons);
  if (narrow_)
    narrow_entries_.reserve(static_cast<std::size_t>(n));
  else
    wide_entries_.reserve(static_cast<std::size_t>(n));
}

void reserved_log::on_wavefront(std::span<const index_t> wave) {
  const auto append = [&](auto& v) {
    if (v.size() + wave.size() > v.capacity())
      throw logic_error("wavefront log: more wavefront entries than the neurons it was reserved "
                        "for");
    const std::size_t at = v.size();
    v.resize(at + wave.size());
    for (std::size_t q = 0; q < wave.size(); ++q)
      v[at + q] = static_cast<typename std::decay_t<decltype(v)>::value_type>(wave[q]);
    offsets.push_back(static_cast<index_t>(v.size()));
  };
  if (narrow_)
    append(narrow_entries_);
  else
    append(wide_entries_);
}

run_result plain_run(sapf::sapf_field& f, const execution_context& ctx, run_options opt, index_t) {
  return run(f, ctx, opt);
}

index_t free_cells(std::span<const std::uint8_t> occupancy) {
  index_t n = 0;
  for (const auto o : occupancy) n += o ? 0 : 1;
  return n;
}

index_t free_cell(const shape& grid, std::span<const std::uint8_t> occupancy,
                  std::span<const std::int64_t> coords, const std::string& source,
                  const char* what) {
  return free_cell(
      grid, [&](index_t i) { return occupancy[static_cast<std::size_t>(i)] != 0; }, coords, source,
      what);
}

index_t free_cell(const shape& grid, const std::function<bool(index_t)>& blocked,
                  std::span<const std::int64_t> coords, const std::string& source,
                  const char* what) {
  const int rank = grid.rank();
  std::string msg = source;
  msg += ": ";
  msg += what;
  msg += ' ';
  msg += coords_text(coords);
  if (static_cast<int>(coords.size()) != rank) {
    msg += " has " + std::to_string(coords.size()) + " coordinates, expected " +
           std::to_string(rank) + ", one per axis";
    throw input_error(msg);
  }
  if (!grid.contains(coords)) {
    // 2-D: the words `wenn simulate` has always used for a map's column X and row Y.
    if (rank == 2) {
      msg += " is off the map, expected 0 <= X < " + std::to_string(grid.dim(0)) +
             " and 0 <= Y < " + std::to_string(grid.dim(1));
    } else {
      msg += " is off the grid, expected";
      for (int a = 0; a < rank; ++a) {
        msg += a == 0 ? " " : (a + 1 == rank ? " and " : ", ");
        msg += "0 <= i" + std::to_string(a) + " < " + std::to_string(grid.dim(a));
      }
    }
    throw input_error(msg);
  }
  const index_t i = grid.linear(coords);
  if (blocked(i)) {
    msg += " is on an obstacle, expected a free cell";
    throw input_error(msg);
  }
  return i;
}

std::unique_ptr<simulation> simulate(const simulation_request& rq) {
  if (static_cast<index_t>(rq.occupancy.size()) != rq.grid.size())
    throw logic_error("simulate: occupancy does not fit the grid");
  const index_t goal = free_cell(rq.grid, rq.occupancy, rq.goal, rq.source, "goal");
  std::optional<index_t> start;
  if (rq.start) start = free_cell(rq.grid, rq.occupancy, *rq.start, rq.source, "start");
  check_memory(rq.source, static_cast<double>(rq.grid.size()),
               field_bytes_per_cell(neighbourhood_slots(rq.grid.rank(), rq.neighbourhood)),
               rq.max_memory);

  auto sim = std::make_unique<simulation>(sapf::sapf_field(rq.grid, rq.neighbourhood));
  sapf::sapf_field& f = sim->field;
  sapf::map_cspace(f, rq.occupancy, goal);
  const execution_context ctx(rq.threads);
  sim->goal = goal;
  sim->start = start;
  sim->threads = ctx.threads();
  sim->free_neurons = free_cells(rq.occupancy);
  // World units are cells, cell c covering [c, c+1) on every axis: the unit cells
  // make_field_meta gives.
  sim->meta = make_field_meta(f.grid_shape(), rq.neighbourhood, std::string(to_string(rq.mode)),
                              ctx.threads(), goal, grid_axes(rq.grid.rank()));
  if (rq.start) sim->meta.start = *rq.start;

  std::optional<run_file_writer> writer;
  if (!rq.out.empty()) writer.emplace(rq.out, rq.command_line, rq.file_options);
  run_options opt;
  opt.mode = rq.mode;
  opt.max_cycles = rq.max_cycles;

  const auto t0 = std::chrono::steady_clock::now();
  const field_run fr =
      run_field(f, ctx, opt, rq.runner, sim->free_neurons, writer ? &*writer : nullptr, "map",
                sim->meta, rq.occupancy, rq.log);
  sim->result = fr.result;
  sim->field_seconds = fr.run_seconds;
  if (sim->result.status == run_status::cancelled) return sim; // the writer deletes its file
  if (writer) writer->commit();
  sim->total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sim;
}

field_run run_field(sapf::sapf_field& f, const execution_context& ctx, run_options opt,
                    const field_runner& runner, index_t free_neurons, run_file_writer* writer,
                    const std::string& name, field_meta& meta,
                    std::span<const std::uint8_t> occupancy, reserved_log* log) {
  run_file_writer::field_writer* fw =
      writer ? &writer->begin_field(name, meta, occupancy) : nullptr;
  if (log) log->reserve(free_neurons, f.size());
  run_sink sink(fw, log);
  opt.sink = &sink;
  field_run out;
  const auto t0 = std::chrono::steady_clock::now();
  out.result = runner(f, ctx, opt, free_neurons);
  out.run_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  meta.cycles = out.result.wavefronts;
  if (fw && out.result.status != run_status::cancelled) finish_field(*fw, f);
  return out;
}

} // namespace wenn::tools
