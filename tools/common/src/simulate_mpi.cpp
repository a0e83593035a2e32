#include "wenn/tools/simulate_mpi.hpp"

#include "slab_parts.hpp"

#include "wenn/engine/slab.hpp"
#include "wenn/mpi/run.hpp"
#include "wenn/runfile/parallel_writer.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <unistd.h>

namespace wenn::tools {
namespace {

// This rank's part of every wavefront, on its way to the file: its entries as the file
// stores them (uint32 in a field of at most 2^32 neurons) and where each part lies in the
// whole log, handed to the writer whenever the whole log has grown by a batch since the
// last time. Every rank sees the same totals, so all hand over in the same cycles (the
// write is collective); a rank holds about its share of a batch, never its whole log.
class slab_log : public mpi::slab_sink {
public:
  slab_log(parallel_run_file_writer* writer, bool narrow) : writer_(writer), narrow_(narrow) {
    // A batch's room up front: growing with the log would copy it and fault in fresh
    // pages mid-run (bench/README.md, "Over MPI ranks").
    if (!writer_) return;
    if (narrow_)
      narrow_entries_.reserve(static_cast<std::size_t>(batch));
    else
      wide_entries_.reserve(static_cast<std::size_t>(batch));
  }
  void on_wavefront(std::span<const index_t> own, index_t before, index_t total) override {
    const index_t at_total = offsets.back();
    offsets.push_back(at_total + total);
    if (!writer_) return;
    placed_.push_back(at_total + before);
    lengths_.push_back(static_cast<index_t>(own.size()));
    if (narrow_)
      for (const index_t j : own) narrow_entries_.push_back(static_cast<std::uint32_t>(j));
    else
      wide_entries_.insert(wide_entries_.end(), own.begin(), own.end());
    pending_ += total;
    if (pending_ >= batch) flush();
  }
  /// What is left to the writer (collective).
  void flush() {
    if (!writer_) return;
    const auto bytes = narrow_ ? std::as_bytes(std::span<const std::uint32_t>(narrow_entries_))
                               : std::as_bytes(std::span<const index_t>(wide_entries_));
    writer_->append_wavefronts({bytes, placed_, lengths_}, offsets.back());
    narrow_entries_.clear();
    wide_entries_.clear();
    placed_.clear();
    lengths_.clear();
    pending_ = 0;
  }
  std::vector<index_t> offsets{0}; ///< the whole log's

private:
  // Whole-log entries a batch: 2^20, 4 MiB of uint32 over all ranks (tests/mpi's
  // log_in_batches case has more).
  static constexpr index_t batch = index_t{1} << 20;
  parallel_run_file_writer* writer_;
  bool narrow_;
  std::vector<std::uint32_t> narrow_entries_;
  std::vector<index_t> wide_entries_;
  std::vector<index_t> placed_, lengths_;
  index_t pending_ = 0;
};

// The temporary file's name for the signal handler: mpirun ends the other ranks with
// SIGTERM when one dies, and a rank waiting on the dead one never reaches a check of a
// flag; the handler removes the file itself (unlink is async-signal-safe) and ends.
char pending_file[4096];

extern "C" void remove_and_end(int sig) {
  if (pending_file[0]) ::unlink(pending_file);
  ::_exit(128 + sig);
}

void watch(const std::filesystem::path& p) {
  remove_on_termination(p);
}

void unwatch() {
  remove_on_termination({});
}

// "wenn: rank R of P: what", the line a failing rank says itself with.
void say_failed(const mpi::communicator& comm, const char* what) {
  std::fprintf(stderr, "wenn: rank %d of %d: %s\n", comm.rank(), comm.size(), what);
}

} // namespace

void agree(const mpi::communicator& comm,
           const std::function<int(const std::exception&)>& exit_code_of,
           const std::function<void()>& f) {
  std::exception_ptr failure;
  std::string what;
  int code = 0;
  try {
    f();
  } catch (const std::exception& e) {
    failure = std::current_exception();
    what = e.what();
    code = exit_code_of(e);
  }
  const std::int64_t failed = comm.sum(failure ? 1 : 0);
  if (failed == 0) return;
  const auto worst = static_cast<int>(comm.max(code));
  if (failed == comm.size()) std::rethrow_exception(failure);
  if (failure) say_failed(comm, what.c_str());
  throw reported_error(error_kind::input, "ranks failed", worst);
}

void remove_on_termination(const std::filesystem::path& path) {
  if (path.empty()) {
    pending_file[0] = '\0';
    return;
  }
  std::snprintf(pending_file, sizeof pending_file, "%s", path.c_str());
  std::signal(SIGTERM, remove_and_end);
  std::signal(SIGINT, remove_and_end);
}

void fail_alone(const mpi::communicator& comm, const std::exception& e, int code) {
  say_failed(comm, e.what());
  if (pending_file[0]) ::unlink(pending_file);
  comm.abort(code);
}

std::vector<index_t> slab_bounds(const shape& grid, stepper_mode mode,
                                 std::span<const index_t> free_per_row, int ranks) {
  const index_t row = grid.size() / grid.dim(0);
  // The event stepper's work follows the free neurons, the sweep's every neuron.
  std::vector<index_t> weights(static_cast<std::size_t>(grid.dim(0)), row);
  if (mode == stepper_mode::event) weights.assign(free_per_row.begin(), free_per_row.end());
  return partition_rows(weights, ranks);
}

std::pair<index_t, index_t> held_rows(const shape& grid, std::span<const index_t> bounds,
                                      int rank) {
  const slab s(grid, bounds, rank);
  if (s.empty()) return {0, 0};
  return {s.first_row() - (s.low_halo() ? 1 : 0), s.end_row() + (s.high_halo() ? 1 : 0)};
}

std::unique_ptr<slab_simulation>
simulate_slabs(const simulation_request& rq, const slab_occupancy* given,
               const mpi::communicator& comm, std::function<bool(const cycle_report&)> on_cycle,
               const std::function<int(const std::exception&)>& exit_code_of) {
  const shape& grid = rq.grid;
  const index_t rows = grid.dim(0), row = grid.size() / rows;
  // The whole occupancy on every rank: each takes its part of it.
  slab_occupancy whole;
  if (!given) {
    if (static_cast<index_t>(rq.occupancy.size()) != grid.size())
      throw logic_error("simulate: occupancy does not fit the grid");
    whole.free_per_row = free_cells_per_row(grid, rq.occupancy);
    const auto [lo, hi] =
        held_rows(grid, slab_bounds(grid, rq.mode, whole.free_per_row, comm.size()), comm.rank());
    whole.first_row = lo;
    for (index_t r = lo; r < hi; ++r) {
      const auto from =
          rq.occupancy.begin() + static_cast<std::ptrdiff_t>(((r % rows + rows) % rows) * row);
      whole.rows.insert(whole.rows.end(), from, from + static_cast<std::ptrdiff_t>(row));
    }
    for (const auto* c : {&rq.goal, rq.start ? &*rq.start : nullptr})
      if (c)
        whole.named.push_back(
            grid.contains(*c) && rq.occupancy[static_cast<std::size_t>(grid.linear(*c))] ? 1 : 0);
  }
  const slab_occupancy& occ = given ? *given : whole;
  auto sim = std::make_unique<slab_simulation>();
  std::size_t named = 0;
  const auto check = [&](const std::vector<std::int64_t>& c, const char* what) {
    const bool b = named < occ.named.size() && occ.named[named] != 0;
    ++named;
    return free_cell(
        grid, [b](index_t) { return b; }, c, rq.source, what);
  };
  sim->goal = check(rq.goal, "goal");
  if (rq.start) sim->start = check(*rq.start, "start");
  if (rq.file_options.compression != wavefront_compression::none)
    throw input_error(rq.source + ": --compress " + to_string(rq.file_options.compression) +
                      " is not written over MPI ranks (parallel HDF5 writes raw datasets here); "
                      "expected --compress none");
  sim->bounds = slab_bounds(grid, rq.mode, occ.free_per_row, comm.size());
  const slab s(grid, sim->bounds, comm.rank());
  if (!s.empty() && static_cast<index_t>(occ.rows.size()) != s.local_shape().size())
    throw logic_error("simulate_slabs: the rows given are not the slab's");
  // Each rank guards its own memory (its slab with its halos, against its own machine's
  // available memory or --max-memory); a rank that refuses says so, and every rank
  // stops with it.
  agree(comm, exit_code_of, [&] {
    check_memory(rq.source, s.empty() ? 0.0 : static_cast<double>(s.local_shape().size()),
                 field_bytes_per_cell(neighbourhood_slots(grid.rank(), rq.neighbourhood)),
                 rq.max_memory);
  });
  for (const index_t n : occ.free_per_row) sim->free_neurons += n;
  const execution_context ctx(rq.threads);
  sim->threads = ctx.threads();
  sim->meta = make_field_meta(grid, rq.neighbourhood, std::string(to_string(rq.mode)),
                              ctx.threads(), sim->goal, grid_axes(grid.rank()));
  if (rq.start) sim->meta.start = *rq.start;

  const auto t0 = std::chrono::steady_clock::now();
  std::optional<parallel_run_file_writer> writer;
  if (!rq.out.empty()) {
    writer.emplace(rq.out, rq.command_line, comm);
    watch(writer->temporary_path());
  }
  try {
    // The slab's own field: its rows of the occupancy, halos included, and the goal
    // wherever the slab holds it.
    std::optional<sapf::sapf_field> f = slab_field(s, rq.neighbourhood, sim->goal, occ.rows);
    sim->owned = s.empty() ? 0 : s.owned_hi() - s.owned_lo();
    // The occupancy goes to the file before the run, its log during it.
    if (writer)
      writer->begin_field("map", sim->meta, {s.first_row() * row, sim->owned},
                          std::span<const std::uint8_t>(occ.rows).subspan(
                              static_cast<std::size_t>(s.empty() ? 0 : s.owned_lo()),
                              static_cast<std::size_t>(sim->owned)));
    slab_log log(writer ? &*writer : nullptr, narrow_wavefront_indices(grid.size()));
    mpi::slab_run_options opt;
    opt.run.mode = rq.mode;
    opt.run.max_cycles = rq.max_cycles;
    opt.run.on_cycle = std::move(on_cycle);
    opt.sink = &log;
    const auto t1 = std::chrono::steady_clock::now();
    sim->result = mpi::run_slab(f ? &*f : nullptr, s, sim->bounds, grid.periodic(0), ctx, opt, comm,
                                sim->stats);
    sim->field_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count();
    spdlog::debug("rank {}: rows [{}, {}), {} cycles, {} halo messages, {} halo bytes, {:.3f} s "
                  "halo, {:.3f} s agreeing",
                  comm.rank(), s.first_row(), s.end_row(), sim->stats.cycles, sim->stats.messages,
                  sim->stats.bytes, sim->stats.halo_seconds, sim->stats.agree_seconds);
    sim->meta.cycles = sim->result.wavefronts;
    std::int64_t at_start = 0;
    if (sim->start && f) {
      const index_t g = *sim->start;
      if (g >= s.first_row() * row && g < s.end_row() * row)
        at_start = f->activation()[static_cast<std::size_t>(s.to_local(g))];
    }
    sim->start_activation = comm.max(at_start);
    if (sim->result.status == run_status::cancelled) {
      unwatch();
      return sim; // the writer removes its file
    }
    if (writer) {
      log.flush();
      std::span<const std::byte> activation, weights;
      if (f) {
        const auto lo = static_cast<std::size_t>(s.owned_lo());
        const auto n = static_cast<std::size_t>(sim->owned);
        activation = std::as_bytes(f->activation().subspan(lo, n));
        const auto wb = f->weight_bytes().size() / static_cast<std::size_t>(f->size());
        weights = std::as_bytes(f->weight_bytes().subspan(lo * wb, n * wb));
      }
      writer->finish_field(sim->result.wavefronts, log.offsets, activation, weights);
      writer->commit();
    }
  } catch (const std::exception& e) {
    // This rank alone may be here; its file is the one watched (watch above).
    fail_alone(comm, e, exit_code_of(e));
  }
  unwatch();
  sim->total_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return sim;
}

} // namespace wenn::tools
