// `wenn verify RUN.h5`: every field of the run file simulated again and compared bit for
// bit (tools/common/verify.hpp); "verified: ..." per field, or the first difference on
// stderr (exit 4).
#include "commands.hpp"
#include "progress.hpp"

#include "wenn/tools/verify.hpp"

#include <cstdio>

namespace wenn::cli {
namespace {} // namespace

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

} // namespace wenn::cli
