#pragma once
// What the command-line tests share: a fresh folder per test, running the `wenn`
// binary with its output captured, and random maps with a fixed seed.
#include "../test_temp_dir.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace wenn::testing {

struct result {
  int code;
  std::string out, err;
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A random Moving AI map, 0.3 blocked, with (1, 1) free.
inline std::string random_map(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::ostringstream s;
  s << "type octile\nheight " << h << "\nwidth " << w << "\nmap\n";
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      s << ((x == 1 && y == 1) || std::bernoulli_distribution(0.7)(rng) ? '.' : '@');
    s << "\n";
  }
  return s.str();
}

/// A test with its own empty folder under the temporary directory.
class cli_test : public ::testing::Test {
protected:
  void SetUp() override { dir = wenn::test::temp_dir(); }
  /// Runs `wenn ARGS` with no input (or `input` as stdin); stdout and stderr captured.
  result wenn(const std::string& args, const std::filesystem::path& input = "/dev/null") const {
    std::string cmd = WENN_BINARY;
    cmd += ' ';
    cmd += args;
    cmd += " > " + (dir / "stdout").string() + " 2> " + (dir / "stderr").string() + " < " +
           input.string();
    const int st = std::system(cmd.c_str());
    return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, slurp(dir / "stdout"), slurp(dir / "stderr")};
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
  }
  std::filesystem::path dir;
};

} // namespace wenn::testing
