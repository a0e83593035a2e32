#include "progress.hpp"

#include "wenn/engine/stop_point.hpp"

#include <csignal>
#include <cstdio>
#include <unistd.h>

namespace wenn::cli {

std::atomic<bool> interrupted{false};

namespace {
extern "C" void on_signal(int) {
  interrupted.store(true);
}
} // namespace

void install_interrupt_handler() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

progress_line::progress_line(std::int64_t free_neurons)
    : tty_(::isatty(STDERR_FILENO) != 0), free_(free_neurons), start_(clock::now()), last_(start_) {
}

progress_line::~progress_line() {
  if (shown_) std::fprintf(stderr, "\r\033[K");
}

bool progress_line::update(std::int64_t wavefronts, std::int64_t active) {
  stop_point("wavefront", wavefronts); // before the check, so a Ctrl-C sent there stops here
  if (interrupted.load()) return false;
  if (!tty_) return true;
  const auto now = clock::now();
  if (now - start_ < std::chrono::seconds(1) || now - last_ < std::chrono::milliseconds(200))
    return true;
  last_ = now;
  shown_ = true;
  const double pct =
      free_ > 0 ? 100.0 * static_cast<double>(active) / static_cast<double>(free_) : 0.0;
  std::fprintf(stderr, "\r\033[Kcycle %lld: %lld of %lld free neurons active (%.1f%%)",
               static_cast<long long>(wavefronts), static_cast<long long>(active),
               static_cast<long long>(free_), pct);
  std::fflush(stderr);
  return true;
}

run_result run_with_progress(sapf::sapf_field& f, const execution_context& ctx, run_options opt,
                             index_t free_neurons) {
  progress_line progress(free_neurons);
  opt.on_cycle = [&](const cycle_report& r) { return progress.update(r.wavefronts, r.active); };
  return run(f, ctx, opt);
}

} // namespace wenn::cli
