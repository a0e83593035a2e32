// Fuzz target: the run-file reader, everything it offers read once (read_run_file.hpp).
// Refusals are run_file_error or input_error; anything else is a finding.
#include "fuzz_file.hpp"
#include "read_run_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)wenn::fuzz::read_run_file(wenn::fuzz::input_file(data, size, ".h5"));
  return 0;
}
