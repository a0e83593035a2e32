// `wenn`: the command line. Errors the user can fix print one line and exit 2; see the
// README for every exit code. Every subcommand's options are declared here, so that CLI11
// is compiled once (commands.hpp).
#include "commands.hpp"
#include "progress.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/tools/logging.hpp"

#ifdef WENN_MPI
#include "wenn/mpi/communicator.hpp"
#include "wenn/tools/simulate_mpi.hpp"
#endif

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace wenn::cli {
namespace {

using command = std::function<int()>;

/// --mode sweep|event and --threads N, the same on every command that runs a field.
void add_stepper_options(CLI::App* sub, std::string& mode, int& threads) {
  sub->add_option("--mode", mode, "stepper: sweep (every neuron, every cycle) or event")
      ->check(CLI::IsMember({"sweep", "event"}))
      ->capture_default_str();
  sub->add_option("--threads", threads, "threads (default: all cores)")->check(CLI::PositiveNumber);
}

/// "--max-memory SIZE": bytes, or a number with K, M, G or T (powers of 1024); see
/// tools/common/memory.hpp.
void add_memory_option(CLI::App* sub, std::string& max_memory) {
  sub->add_option("--max-memory", max_memory,
                  "refuse a run whose field would need more memory (e.g. 8G, 512M; default: "
                  "the available memory)");
}

/// "--compress none|lz4": how the run file stores the wavefront log (docs/RUN_FILE.md,
/// "Compression"); the same on every command that writes one from a run.
void add_compress_option(CLI::App* sub, std::string& compress) {
  sub->add_option("--compress", compress,
                  "the run file's wavefront log: none (raw) or lz4 (byte shuffle and LZ4, "
                  "HDF5's plugin from Debian's hdf5-filter-plugin)")
      ->check(CLI::IsMember({"none", "lz4"}))
      ->capture_default_str();
}

command add_simulate(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<simulate_args>();
  CLI::App* sub = app.add_subcommand(
      "simulate", "Run one WENN field over an image map and log every wavefront");
  sub->add_option("--map", args->map, "PGM (P2/P5) or Moving AI .map file")->required();
  sub->add_option("--goal", args->goal, "goal cell: X (column) Y (row from the top), from 0")
      ->required()
      ->expected(2);
  sub->add_option("--start", args->start,
                  "start cell X Y: the summary says whether the wave reached it")
      ->expected(2);
  add_stepper_options(sub, args->mode, args->threads);
  sub->add_option("--neighbourhood", args->neighbourhood,
                  "K: every k-neighbour with k <= K (1 or 2)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  sub->add_option("--out", args->out, "run file to write (HDF5)")->required();
  add_memory_option(sub, args->max_memory);
  add_compress_option(sub, args->compress);
  return [args, command_line] { return simulate(*args, command_line); };
}

command add_replay(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<replay_args>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Rebuild a field from its run file, per wavefront or at one cycle");
  sub->add_option("RUN.h5", args->file, "run file to read")->required();
  sub->add_option("--field", args->field, "field to replay (default: the file's only field)");
  sub->add_option("--cycle", args->cycle,
                  "print the state at cycle K, after wavefronts 0..K-1 (0 = rest, C = equilibrium)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--csv", args->csv, "write the per-wavefront table to FILE (every row)");
  sub->add_option("--export", args->export_path,
                  "write the state at cycle K (default: C) as a one-field run file");
  return [args, command_line] { return replay_command(*args, command_line); };
}

command add_verify(CLI::App& app, const std::string&) {
  auto args = std::make_shared<verify_args>();
  CLI::App* sub = app.add_subcommand(
      "verify", "Simulate every field of a run file again and compare it bit for bit");
  sub->add_option("RUN.h5", args->file, "run file to verify")->required();
  return [args] { return verify(*args); };
}

command add_plan(CLI::App& app, const std::string& command_line) {
  auto args = std::make_shared<plan_args>();
  CLI::App* sub = app.add_subcommand("plan", "Plan a holonomic (and, for car-like robots, a "
                                             "Reeds-Shepp) path for every robot of a scenario");
  sub->add_option("scenario", args->scenario, "scenario file (docs/SCENARIO_FORMAT.md)")
      ->required();
  sub->add_option("--out", args->out, "run file to write (HDF5)")->required();
  add_stepper_options(sub, args->mode, args->threads);
  sub->add_option(
      "--figures", args->figures,
      "also draw the figures (PNG, and a GIF of several robots moving) into this folder");
  add_memory_option(sub, args->max_memory);
  add_compress_option(sub, args->compress);
  return [args, command_line] { return plan(*args, command_line); };
}

command add_rs(CLI::App& app, const std::string&) {
  auto args = std::make_shared<rs_args>();
  CLI::App* sub = app.add_subcommand(
      "rs", "The shortest Reeds-Shepp curve between two poses (angles in degrees)");
  // The six numbers are taken as extras, not a positional option: CLI11 reads "-.5" as
  // an unknown option, not as a positional value.
  sub->allow_extras();
  // Extras stay here rather than falling through to `wenn`, which would refuse them
  // (so -v goes before `rs`: `wenn -v rs ...`).
  sub->fallthrough(false);
  sub->footer("Positionals: X0 Y0 TH0 X1 Y1 TH1 (degrees); none: one query per line of "
              "standard input.");
  sub->add_option("--radius", args->radius, "turning radius, > 0")->required();
  sub->add_flag("--json", args->json, "one JSON object per result");
  return [args, sub] {
    args->values = sub->remaining();
    return run_rs(*args);
  };
}

#ifdef WENN_MPI
std::optional<wenn::mpi::session> mpi_session;
#endif

} // namespace

int exit_code_of(const std::exception& e) {
  if (const auto* w = dynamic_cast<const wenn::error*>(&e)) {
    switch (w->kind()) {
    case wenn::error_kind::input:
    case wenn::error_kind::run_file:
      return exit_bad_input;
    case wenn::error_kind::write:
      return exit_write_failed;
    case wenn::error_kind::internal:
      return exit_internal;
    }
  }
  return exit_internal;
}

#ifdef WENN_MPI
int world_rank() {
  return mpi_session ? wenn::mpi::communicator().rank() : 0;
}
int world_size() {
  return mpi_session ? wenn::mpi::communicator().size() : 1;
}
#else
int world_rank() {
  return 0;
}
int world_size() {
  return 1;
}
#endif

} // namespace wenn::cli

int main(int argc, char** argv) {
  using namespace wenn::cli;
#ifdef WENN_MPI
  // MPI only when a launcher started us: one process on its own never needs it.
  if (wenn::mpi::launched_by_mpirun()) mpi_session.emplace(argc, argv);
#endif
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
          if (world_size() > 1 && name != "simulate" && name != "plan")
            throw wenn::input_error("wenn " + name +
                                    " runs as one process; over MPI ranks only `wenn simulate` "
                                    "and `wenn plan` run (docs/ARCHITECTURE.md, \"Over several "
                                    "processes\")");
          const auto t0 = std::chrono::steady_clock::now();
          const int code = run();
          spdlog::info("{} done in {:.3f} s, exit code {}", name,
                       std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                       code);
          return code;
        }
    return exit_internal;
  } catch (const std::exception& e) {
    // Over MPI ranks every rank meets the same error in the same request; rank 0 says
    // it. (A rank that fails alone says so itself: simulate_mpi.hpp.)
#ifdef WENN_MPI
    if (const auto* r = dynamic_cast<const wenn::tools::reported_error*>(&e)) return r->exit_code();
#endif
    const int code = exit_code_of(e);
    if (world_rank() == 0)
      std::fprintf(stderr, "wenn: %s%s\n", code == exit_internal ? "internal error: " : "",
                   e.what());
    return code;
  }
}
