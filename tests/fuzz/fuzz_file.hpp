#pragma once
// The map and run-file readers take a path: each input goes to a file of this process's
// own, rewritten for every input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

namespace wenn::fuzz {

inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size,
                                        const char* suffix) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("wenn_fuzz_" + std::to_string(getpid()) + suffix);
  std::ofstream(p, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

} // namespace wenn::fuzz
