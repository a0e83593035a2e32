// `wenn verify RUN.h5`: every field of the run file simulated again and compared bit for
// bit (tools/common/verify.hpp); "verified: ..." per field, or the first difference on
// stderr (exit 4).
#include "commands.hpp"
#include "progress.hpp"

#include "wenn/tools/verify.hpp"

#include <cstdio>
#include <memory>

namespace wenn::cli {
namespace {

struct verify_args {
  std::string file;
};

int verify(const verify_args& a) {
  int code = exit_ok;
  tools::verify_file(a.file, run_with_progress, [&](const tools::field_verdict& v) {
    if (v.cancelled) {
      std::fprintf(stderr, "\nwenn: interrupted while verifying field %s\n", v.field.c_str());
      code = exit_interrupted;
    } else if (v.difference) {
      std::fprintf(stderr, "wenn verify: %s\n", v.difference->c_str());
      code = exit_mismatch;
    } else {
      std::printf("verified: %s\n", v.summary.c_str());
      std::fflush(stdout);
    }
  });
  return code;
}

} // namespace

command add_verify(CLI::App& app, const std::string&) {
  auto args = std::make_shared<verify_args>();
  CLI::App* sub = app.add_subcommand(
      "verify", "Simulate every field of a run file again and compare it bit for bit");
  sub->add_option("RUN.h5", args->file, "run file to verify")->required();
  return [args] { return verify(*args); };
}

} // namespace wenn::cli
