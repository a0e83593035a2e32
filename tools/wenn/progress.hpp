#pragma once
// A progress line on stderr for runs longer than a second, only on a terminal; and the
// interrupt flag that Ctrl-C sets, so a run stops between cycles and leaves no file.
#include "wenn/engine/run.hpp"
#include "wenn/runfile/run_file.hpp"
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

} // namespace wenn::cli
