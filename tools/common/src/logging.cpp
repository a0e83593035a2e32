#include "wenn/tools/logging.hpp"

#include "wenn/engine/errors.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <string>
#include <string_view>

namespace wenn::tools {

spdlog::level::level_enum log_level(const char* env, int verbosity) {
  auto level = spdlog::level::warn;
  if (env != nullptr && *env != '\0') {
    const std::string_view text(env);
    constexpr std::string_view names[] = {"trace", "debug", "info", "warn", "error", "off"};
    constexpr spdlog::level::level_enum levels[] = {spdlog::level::trace, spdlog::level::debug,
                                                    spdlog::level::info,  spdlog::level::warn,
                                                    spdlog::level::err,   spdlog::level::off};
    const auto* at = std::find(std::begin(names), std::end(names), text);
    if (at == std::end(names)) {
      std::string msg = "WENN_LOG_LEVEL is '";
      msg += text;
      msg += "', expected trace, debug, info, warn, error or off";
      throw input_error(msg);
    }
    level = levels[at - std::begin(names)];
  }
  if (verbosity > 0) {
    const auto from_flags = verbosity == 1   ? spdlog::level::info
                            : verbosity == 2 ? spdlog::level::debug
                                             : spdlog::level::trace;
    level = std::min(level, from_flags); // lower is more verbose
  }
  return level;
}

void set_up_logging(spdlog::level::level_enum level) {
  // Not the colour sink: its escape codes would end up in redirected stderr. The
  // thread-safe one: the run-file writer's thread logs too.
  auto logger = spdlog::stderr_logger_mt("wenn");
  logger->set_pattern("wenn: [%l] %v");
  logger->set_level(level);
  logger->flush_on(spdlog::level::trace); // lines appear in order with our other stderr
  spdlog::set_default_logger(logger);
}

} // namespace wenn::tools
