// Fuzz target: the PGM (P2, P5) and Moving AI .map readers, chosen by content.
#include "fuzz_file.hpp"

#include "wenn/engine/errors.hpp"
#include "wenn/maps/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = wenn::fuzz::input_file(data, size, ".map");
  try {
    const auto grid = wenn::maps::read_map(path);
    if (grid.cells.size() != static_cast<std::size_t>(grid.width * grid.height)) __builtin_trap();
  } catch (const wenn::input_error&) {
  }
  return 0;
}
