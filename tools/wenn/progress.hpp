#pragma once
// A progress line on stderr for runs longer than a second, only on a terminal; and the
// interrupt flag that Ctrl-C sets, so a run stops between cycles and leaves no file.
#include <atomic>
#include <chrono>
#include <cstdint>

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

} // namespace wenn::cli
