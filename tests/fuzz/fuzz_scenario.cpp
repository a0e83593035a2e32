// Fuzz target: the scenario reader. Any input either parses or is refused with
// input_error; anything else (a crash, a sanitizer report, another exception) is a bug.
#include "wenn/engine/errors.hpp"
#include "wenn/scenario/scenario.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    wenn::scenario::parse(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.ws");
  } catch (const wenn::input_error&) {
  }
  return 0;
}
