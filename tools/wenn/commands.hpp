#pragma once
// The subcommands of `wenn`. Each registers its options on the CLI11 app and returns
// the function that runs it; that function returns the process exit code.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>

namespace wenn::cli {

/// Exit codes, documented in the README.
inline constexpr int exit_ok = 0;
inline constexpr int exit_internal = 1;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_no_path = 3;
inline constexpr int exit_mismatch = 4;     ///< `wenn verify`: the file differs from a re-run
inline constexpr int exit_write_failed = 5; ///< the run file could not be written (disk full)
inline constexpr int exit_interrupted = 130;

using command = std::function<int()>;

/// --mode sweep|event and --threads N, the same on every command that runs a field.
inline void add_stepper_options(CLI::App* sub, std::string& mode, int& threads) {
  sub->add_option("--mode", mode, "stepper: sweep (every neuron, every cycle) or event")
      ->check(CLI::IsMember({"sweep", "event"}))
      ->capture_default_str();
  sub->add_option("--threads", threads, "threads (default: all cores)")->check(CLI::PositiveNumber);
}

/// "--max-memory SIZE": bytes, or a number with K, M, G or T (powers of 1024); see
/// tools/common/memory.hpp.
inline void add_memory_option(CLI::App* sub, std::string& max_memory) {
  sub->add_option("--max-memory", max_memory,
                  "refuse a run whose field would need more memory (e.g. 8G, 512M; default: "
                  "the available memory)");
}

/// "--compress none|lz4": how the run file stores the wavefront log (docs/RUN_FILE.md,
/// "Compression"); the same on every command that writes one from a run.
inline void add_compress_option(CLI::App* sub, std::string& compress) {
  sub->add_option("--compress", compress,
                  "the run file's wavefront log: none (raw) or lz4 (byte shuffle and LZ4, "
                  "HDF5's plugin from Debian's hdf5-filter-plugin)")
      ->check(CLI::IsMember({"none", "lz4"}))
      ->capture_default_str();
}

/// `wenn simulate`: one field from an image map, written to a run file.
command add_simulate(CLI::App& app, const std::string& command_line);

/// `wenn replay`: a field's run rebuilt from its run file, without simulating.
command add_replay(CLI::App& app, const std::string& command_line);

/// `wenn verify`: every field of a run file simulated again and compared bit for bit.
command add_verify(CLI::App& app, const std::string& command_line);

/// `wenn plan`: holonomic paths for the robots of a scenario file.
command add_plan(CLI::App& app, const std::string& command_line);

/// `wenn rs`: the shortest Reeds-Shepp curve between two poses, or one per stdin line.
command add_rs(CLI::App& app, const std::string& command_line);

} // namespace wenn::cli
