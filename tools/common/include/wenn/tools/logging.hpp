#pragma once
// Logging of the command line and the Python module (spdlog), to stderr and quiet by
// default: the summary and the progress line are not logs and are printed as before.
// Once set_up_logging has run, any part of the tool logs with one line, e.g.
//   spdlog::info("plan: robot {} has no path", name);
#include <spdlog/common.h>

namespace wenn::tools {

/// The level from WENN_LOG_LEVEL (env: trace, debug, info, warn, error or off; null when
/// unset) and the count of -v flags (0 from Python) (-v info, -vv debug, -vvv trace): the more
/// verbose of the two, warn when neither is given. Throws input_error for any other env text.
spdlog::level::level_enum log_level(const char* env, int verbosity);

/// The default logger writes "wenn: [level] message" lines to stderr from `level` up.
void set_up_logging(spdlog::level::level_enum level);

} // namespace wenn::tools
