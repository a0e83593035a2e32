#pragma once
// The subcommands of `wenn`: each one's arguments and the function that runs it, which
// returns the process exit code. Their options are declared in main.cpp, the one file
// that includes CLI11: it is header-only and slow to compile, so one file pays for it.
#include "wenn/engine/shape.hpp"

#include <cstdint>
#include <exception>
#include <optional>
#include <string>
#include <vector>

namespace wenn::cli {

/// Exit codes, documented in the README.
inline constexpr int exit_ok = 0;
inline constexpr int exit_internal = 1;
inline constexpr int exit_bad_input = 2;
inline constexpr int exit_no_path = 3;
inline constexpr int exit_mismatch = 4;     ///< `wenn verify`: the file differs from a re-run
inline constexpr int exit_write_failed = 5; ///< the run file could not be written (disk full)
inline constexpr int exit_interrupted = 130;

/// The exit code of an error: wenn's error kinds (errors.hpp) in one place; any other
/// exception is internal.
int exit_code_of(const std::exception& e);

/// This process's place among the MPI ranks that run a command together: rank 0 of 1
/// unless the MPI build was started by mpirun (main.cpp).
int world_rank();
int world_size();

/// What every command that runs a field into a run file takes, with the same defaults:
/// --mode, --threads, --max-memory and --compress (main.cpp's add_*_option helpers).
struct field_run_args {
  std::string mode = "sweep";
  int threads = 0;
  std::string max_memory;
  std::string compress = "none";
};

/// `wenn simulate`: one field from an image map, written to a run file.
struct simulate_args : field_run_args {
  std::string map;
  std::vector<std::int64_t> goal;
  std::vector<std::int64_t> start;
  int neighbourhood = 1;
  std::string out;
};
int simulate(const simulate_args& a, const std::string& command_line);

/// `wenn replay`: a field's run rebuilt from its run file, without simulating.
struct replay_args {
  std::string file;
  std::string field;
  std::optional<index_t> cycle;
  std::string csv;
  std::string export_path;
};
int replay_command(const replay_args& a, const std::string& command_line);

/// `wenn verify`: every field of a run file simulated again and compared bit for bit.
struct verify_args {
  std::string file;
};
int verify(const verify_args& a);

/// `wenn plan`: holonomic paths for the robots of a scenario file.
struct plan_args : field_run_args {
  std::string scenario;
  std::string out;
  std::string figures;
};
int plan(const plan_args& a, const std::string& command_line);

/// `wenn rs`: the shortest Reeds-Shepp curve between two poses, or one per stdin line.
struct rs_args {
  std::vector<std::string> values; ///< the six numbers, or none: read standard input
  std::string radius;
  bool json = false;
};
int run_rs(const rs_args& a);

} // namespace wenn::cli
