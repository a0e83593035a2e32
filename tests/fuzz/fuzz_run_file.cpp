// Fuzz target: the run-file reader, everything it offers read once: the attributes, the
// scenario, every field and every path. Refusals are run_file_error or input_error.
#include "fuzz_file.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/run_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = wenn::fuzz::input_file(data, size, ".h5");
  try {
    const wenn::run_file_reader rd(path);
    (void)rd.format_version();
    (void)rd.command_line();
    (void)rd.scenario();
    for (const auto& name : rd.field_names()) {
      (void)rd.read_field(name);
      (void)rd.read_path(name, "holonomic");
    }
  } catch (const wenn::run_file_error&) {
  } catch (const wenn::input_error&) {
  }
  return 0;
}
