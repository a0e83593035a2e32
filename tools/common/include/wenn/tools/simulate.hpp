#pragma once
// One SAPF field over an occupancy grid, as `wenn simulate` and Python's
// `wenn.simulate` both run it: goal (and start) checked, memory guarded, the field
// mapped and run, and the run file written when asked, committed only when the run was
// not cancelled, so an interrupted run leaves no file.
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/tools/memory.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace wenn::tools {

/// How a field is run: run() with a progress line at the command line, or with Ctrl-C
/// checks and callbacks into Python. `free_neurons` is what a progress line counts
/// against. Every tool that runs a field takes one of these.
using field_runner = std::function<run_result(sapf::sapf_field&, const execution_context&,
                                              run_options, index_t free_neurons)>;

/// run() as it is, for callers that need nothing around it.
run_result plain_run(sapf::sapf_field& f, const execution_context& ctx, run_options opt,
                     index_t free_neurons);

/// A run's wavefront log in memory, in the run file's layout (neurons, offsets), the
/// neurons as the file stores them: uint32 in a field of at most 2^32 neurons, int64
/// beyond (bench/README.md, "Bytes per neuron": 4 bytes an entry where 8 were). Reserved
/// before the run for every free neuron (each turns active at most once), so that it
/// never moves: the run file's writer reads the wavefronts where the log keeps them
/// (on_wavefront_in_place) instead of copying each a second time.
class reserved_log : public wavefront_sink {
public:
  /// Room for n entries of a field of `field_neurons` neurons.
  void reserve(index_t n, index_t field_neurons);
  /// logic_error if the wavefronts outgrow what was reserved (the writer may be reading
  /// them).
  void on_wavefront(std::span<const index_t> wave) override;
  bool narrow() const { return narrow_; }
  /// Every entry so far (of the type narrow() says), and the last wavefront's.
  std::span<const std::uint32_t> narrow_entries() const { return narrow_entries_; }
  std::span<const index_t> wide_entries() const { return wide_entries_; }
  std::span<const std::uint32_t> last_narrow() const { return narrow_entries().subspan(last_at()); }
  std::span<const index_t> last_wide() const { return wide_entries().subspan(last_at()); }
  std::vector<index_t> offsets{0};

private:
  std::size_t last_at() const { return static_cast<std::size_t>(offsets[offsets.size() - 2]); }
  bool narrow_ = false;
  field_array<std::uint32_t> narrow_entries_;
  field_array<index_t> wide_entries_;
};

/// Where a run's wavefronts go: a run file's field, a caller's log, both or neither;
/// with both, the file takes them from the log.
class run_sink : public wavefront_sink {
public:
  run_sink(run_file_writer::field_writer* file, reserved_log* log) : file_(file), log_(log) {}
  void on_wavefront(std::span<const index_t> neurons) override {
    if (!log_) {
      if (file_) file_->on_wavefront(neurons);
      return;
    }
    log_->on_wavefront(neurons);
    if (!file_) return;
    if (log_->narrow())
      file_->on_wavefront_in_place(log_->last_narrow());
    else
      file_->on_wavefront_in_place(log_->last_wide());
  }

private:
  run_file_writer::field_writer* file_;
  reserved_log* log_;
};

/// One field's run as every tool does it: its wavefronts into the run file's field `name`
/// (when there is a writer; begun here with `meta` and `occupancy`) and into `log` (when
/// given; reserved here for `free_neurons`), meta.cycles set, and the file's field
/// finished unless the run was cancelled. `run_seconds` is the run alone.
struct field_run {
  run_result result;
  double run_seconds = 0;
};
field_run run_field(sapf::sapf_field& f, const execution_context& ctx, run_options opt,
                    const field_runner& runner, index_t free_neurons, run_file_writer* writer,
                    const std::string& name, field_meta& meta,
                    std::span<const std::uint8_t> occupancy, reserved_log* log);

/// Free cells of an occupancy grid (non-zero = obstacle): what progress lines and
/// summaries count against.
index_t free_cells(std::span<const std::uint8_t> occupancy);

/// Grid coordinates as "(3, 4, 0)".
std::string coords_text(std::span<const std::int64_t> coords);

/// The linear index of `coords` on `grid`: input_error naming `source` when it has the
/// wrong number of coordinates, is off the grid or on an obstacle. `what` is "goal" or
/// "start". A 2-D grid speaks of X and Y, the column and row of a map.
index_t free_cell(const shape& grid, std::span<const std::uint8_t> occupancy,
                  std::span<const std::int64_t> coords, const std::string& source,
                  const char* what);
/// The same, where blocked(i) says whether cell i is an obstacle (a process that holds
/// some of the grid asks what it read of the rest).
index_t free_cell(const shape& grid, const std::function<bool(index_t)>& blocked,
                  std::span<const std::int64_t> coords, const std::string& source,
                  const char* what);

struct simulation_request {
  shape grid = shape({1});
  std::span<const std::uint8_t> occupancy; ///< C-order over grid, non-zero = blocked
  std::vector<std::int64_t> goal;          ///< coordinates
  std::optional<std::vector<std::int64_t>> start;
  int neighbourhood = 1;
  stepper_mode mode = stepper_mode::sweep;
  int threads = 0;               ///< <= 0: all cores
  index_t max_cycles = -1;       ///< < 0: until equilibrium
  std::filesystem::path out;     ///< the run file; empty for none
  run_file_options file_options; ///< how the run file is written (its wavefront log's compression)
  std::string command_line;      ///< the run file's command_line attribute
  std::string source;            ///< names the input in messages: the map file, "occupancy"
  memory_limit max_memory;       ///< the user's limit, named as the front end calls it
  reserved_log* log = nullptr;   ///< also receives every wavefront (reserved here); may be null
  field_runner runner = plain_run;
};

struct simulation {
  explicit simulation(sapf::sapf_field f) : field(std::move(f)) {}
  sapf::sapf_field field;
  field_meta meta; ///< as written to the run file, cycles = the wavefronts
  run_result result;
  index_t goal = 0;
  std::optional<index_t> start;
  index_t free_neurons = 0;
  int threads = 1;
  double field_seconds = 0; ///< the run alone
  double total_seconds = 0; ///< with the run file finished and committed
};

/// Runs the request; see the file comment. When result.status is cancelled, no run file
/// was written.
std::unique_ptr<simulation> simulate(const simulation_request& rq);

} // namespace wenn::tools
