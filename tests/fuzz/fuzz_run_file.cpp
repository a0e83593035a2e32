// Fuzz target: the run-file reader, everything it offers read once: the attributes, the
// scenario, every field and every path. Refusals are run_file_error or input_error. Each
// read is tried on its own, so that one refused early (such as a text attribute) does
// not keep the fuzzer from the others.
#include "fuzz_file.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/engine/run_file.hpp"

#include <optional>

namespace {

template <class F>
void attempt(F&& read) {
  try {
    read();
  } catch (const wenn::run_file_error&) {
  } catch (const wenn::input_error&) {
  }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = wenn::fuzz::input_file(data, size, ".h5");
  std::optional<wenn::run_file_reader> rd;
  attempt([&] { rd.emplace(path); });
  if (!rd) return 0;
  attempt([&] { (void)rd->format_version(); });
  attempt([&] { (void)rd->wenn_version(); });
  attempt([&] { (void)rd->command_line(); });
  attempt([&] { (void)rd->scenario(); });
  attempt([&] {
    for (const auto& name : rd->field_names()) {
      attempt([&] { (void)rd->read_field(name); });
      attempt([&] { (void)rd->read_path(name, "holonomic"); });
    }
  });
  return 0;
}
