#pragma once
// Named moments of a run at which a test can catch the whole process (docs/RELIABILITY.md,
// "Moments"). When the environment variable WENN_STOP_AT names a moment, the process
// stops itself (SIGSTOP) the first time it reaches it, so that a test waiting for the stop
// (waitpid with WUNTRACED) kills, interrupts or races it at exactly that point, then
// continues it. A test never has to guess from the clock how far a run has got.
// Unset, as outside the tests, a moment costs a comparison with an empty name.
#include <cstdint>
#include <string_view>

namespace wenn {

/// Stops the process here if WENN_STOP_AT is `moment` (first time only).
void stop_point(std::string_view moment);
/// Stops the process here if WENN_STOP_AT is `moment=k`, such as `wavefront=100`.
void stop_point(std::string_view moment, std::int64_t k);

} // namespace wenn
