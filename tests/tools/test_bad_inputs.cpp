// The bad-input catalogue (tests/bad_inputs/EXPECTED.txt): every broken file gets exit
// code 2, one line on stderr naming the file (and line, where there is one) with what
// was expected, and no output file. Every file in the folder must be listed, so a new
// one cannot be forgotten.
#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

namespace fs = std::filesystem;

namespace {

class bad_inputs : public wenn::testing::cli_test {};

std::map<std::string, std::string> catalogue(const fs::path& folder) {
  std::map<std::string, std::string> out;
  std::ifstream in(folder / "EXPECTED.txt");
  for (std::string l; std::getline(in, l);) {
    if (l.empty() || l[0] == '#') continue;
    const auto bar = l.find(" | ");
    if (bar == std::string::npos) continue;
    out[l.substr(0, bar)] = l.substr(bar + 3);
  }
  return out;
}

} // namespace

TEST_F(bad_inputs, every_file_gets_its_one_line_exit_2_and_no_output) {
  const fs::path folder = fs::path(WENN_SOURCE_DIR) / "tests" / "bad_inputs";
  const auto expected = catalogue(folder);
  ASSERT_GE(expected.size(), 25u);
  std::set<std::string> seen;
  for (const auto& e : fs::directory_iterator(folder)) {
    const std::string name = e.path().filename().string();
    if (name == "EXPECTED.txt") continue;
    seen.insert(name);
    SCOPED_TRACE(name);
    const auto it = expected.find(name);
    ASSERT_NE(it, expected.end()) << "not in EXPECTED.txt";
    // Run from a copy in the test's folder, so that the message names a short path.
    fs::copy_file(e.path(), dir / name, fs::copy_options::overwrite_existing);
    const std::string ext = e.path().extension().string();
    const std::string out = (dir / "out.h5").string();
    std::vector<std::string> commands;
    if (ext == ".ws")
      commands = {"plan " + (dir / name).string() + " --out " + out};
    else if (ext == ".h5")
      commands = {"replay " + (dir / name).string(), "verify " + (dir / name).string()};
    else
      commands = {"simulate --map " + (dir / name).string() + " --goal 0 0 --out " + out};
    for (const auto& c : commands) {
      SCOPED_TRACE(c);
      const auto r = wenn(c);
      EXPECT_EQ(r.code, 2) << r.out << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
      EXPECT_NE(r.err.find(it->second), std::string::npos) << r.err;
      EXPECT_FALSE(fs::exists(out));
      for (const auto& f : fs::directory_iterator(dir))
        EXPECT_NE(f.path().extension(), ".tmp") << f.path();
    }
  }
  for (const auto& [name, message] : expected) EXPECT_TRUE(seen.count(name)) << name << " missing";
}
