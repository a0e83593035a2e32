#pragma once
// A progress line on stderr for runs longer than a second, only on a terminal; and the
// interrupt flag that Ctrl-C sets, so a run stops between cycles and leaves no file.
#include "wenn/engine/run.hpp"
#include "wenn/engine/run_file.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/tools/simulate.hpp"

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace wenn::cli {

/// Set by SIGINT / SIGTERM once install_interrupt_handler() ran.
extern std::atomic<bool> interrupted;
void install_interrupt_handler();

class progress_line {
public:
  explicit progress_line(std::int64_t free_neurons);
  ~progress_line();
  /// Returns false once interrupted.
  bool update(std::int64_t wavefronts, std::int64_t active);

private:
  using clock = std::chrono::steady_clock;
  bool tty_;
  bool shown_ = false;
  std::int64_t free_;
  clock::time_point start_, last_;
};

using tools::free_cells;

/// A tools::field_runner: run(f, ctx, opt) with the progress line over `free_neurons`; Ctrl-C stops
/// it between cycles with status cancelled. opt.on_cycle is replaced.
run_result run_with_progress(sapf::sapf_field& f, const execution_context& ctx, run_options opt,
                             index_t free_neurons);

/// A planning field into the run file: maps `occupancy` (obstacles inhibited) and the
/// goal neuron (excited) onto f, runs it by `mode` with the progress line, streaming its
/// wavefronts to /fields/<name>, and finishes that entry. Nothing, after saying so on
/// stderr, when Ctrl-C stopped the run: the caller exits without committing the file.
std::optional<run_result> run_into_file(sapf::sapf_field& f, run_file_writer& writer,
                                        const std::string& name, const field_meta& meta,
                                        std::span<const std::uint8_t> occupancy, index_t goal,
                                        stepper_mode mode, const execution_context& ctx);

} // namespace wenn::cli
