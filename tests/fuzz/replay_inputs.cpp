// Runs a fuzz target's entry point over files and folders of inputs, without libFuzzer:
// the seed corpus and every input a fuzzer once found, as regression tests in the
// normal build. Exits 0 when every input was handled (a crash ends the process).
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  std::size_t count = 0;
  auto one = [&](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    ++count;
  };
  for (int i = 1; i < argc; ++i) {
    const fs::path p(argv[i]);
    if (fs::is_directory(p)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) one(e.path());
    } else if (fs::exists(p)) {
      one(p);
    }
  }
  std::printf("%zu inputs handled\n", count);
  return count > 0 ? 0 : 1;
}
