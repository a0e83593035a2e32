// `wenn`: the command line. Errors the user can fix print one line and exit 2; see the
// README for every exit code.
#include "commands.hpp"
#include "progress.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/run_file.hpp"
#include "wenn/tools/logging.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

int main(int argc, char** argv) {
  using namespace wenn::cli;
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App app{"wenn: the Wave Expansion Neural Network simulator and motion planner"};
  app.require_subcommand(1);
  app.set_version_flag("--version", WENN_VERSION);
  // Logs go to stderr from warnings up; each -v shows more (info, debug, trace), as does
  // WENN_LOG_LEVEL. Accepted after the subcommand's options too.
  int verbosity = 0;
  app.add_flag("-v,--verbose", verbosity, "log more to stderr: -v info, -vv debug, -vvv trace");
  app.fallthrough();
  // Every subcommand registers itself here; add new ones as one line each.
  const std::vector<std::pair<std::string, command>> commands = {
      {"simulate", add_simulate(app, command_line)},
      {"replay", add_replay(app, command_line)},
      {"verify", add_verify(app, command_line)},
      {"plan", add_plan(app, command_line)},
      {"rs", add_rs(app, command_line)},
  };

  // CLI11 would only say "a subcommand is required" for a misspelt one.
  if (argc > 1 && argv[1][0] != '-' && app.get_subcommands({}).size() > 0) {
    bool known = false;
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      known = known || sub->get_name() == argv[1];
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "wenn: unknown command '%s', expected one of: %s\n", argv[1],
                   names.c_str());
      return exit_bad_input;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help().c_str());
    return exit_ok;
  } catch (const CLI::CallForAllHelp&) {
    std::printf("%s", app.help("", CLI::AppFormatMode::All).c_str());
    return exit_ok;
  } catch (const CLI::CallForVersion&) {
    std::printf("wenn %s\n", WENN_VERSION);
    return exit_ok;
  } catch (const CLI::ParseError& e) {
    std::string msg = e.what();
    for (auto& ch : msg)
      if (ch == '\n') ch = ' ';
    std::fprintf(stderr, "wenn: %s (see wenn --help)\n", msg.c_str());
    return exit_bad_input;
  }

  install_interrupt_handler();
  // Past a file size limit (ulimit -f) a write fails with EFBIG, which the run-file writer
  // reports like a full disk; the signal's default would kill us with the temporary file
  // left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  try {
    wenn::tools::set_up_logging(wenn::tools::log_level(std::getenv("WENN_LOG_LEVEL"), verbosity));
    spdlog::info("wenn {}: {}", WENN_VERSION, command_line);
    for (CLI::App* sub : app.get_subcommands())
      for (const auto& [name, run] : commands)
        if (sub->get_name() == name) {
          const auto t0 = std::chrono::steady_clock::now();
          const int code = run();
          spdlog::info("{} done in {:.3f} s, exit code {}", name,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                       code);
          return code;
        }
    return exit_internal;
  } catch (const wenn::input_error& e) {
    std::fprintf(stderr, "wenn: %s\n", e.what());
    return exit_bad_input;
  } catch (const wenn::run_file_error& e) {
    std::fprintf(stderr, "wenn: %s\n", e.what());
    return exit_bad_input;
  } catch (const wenn::run_file_write_error& e) {
    std::fprintf(stderr, "wenn: %s\n", e.what());
    return exit_write_failed;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wenn: internal error: %s\n", e.what());
    return exit_internal;
  }
}
