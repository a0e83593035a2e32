// The bad-input catalogue (tests/bad_inputs/EXPECTED.txt): every broken file gets exit
// code 2, one line on stderr naming the file (and line, where there is one) with what
// was expected, no output file, and the input byte for byte as it was. Every file in the
// folder must be listed, so a new one cannot be forgotten. Then the commands given an
// output that is one of their inputs (the same path, a symbolic or a hard link): the
// same one line and exit 2, and every input as it was.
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
      EXPECT_EQ(wenn::testing::slurp(dir / name), wenn::testing::slurp(e.path()));
    }
  }
  for (const auto& [name, message] : expected) EXPECT_TRUE(seen.count(name)) << name << " missing";
}

TEST_F(bad_inputs, no_command_writes_over_a_file_it_reads) {
  const fs::path src = fs::path(WENN_SOURCE_DIR) / "scenarios" / "case1.ws";
  fs::copy_file(src, dir / "s.ws");
  write("m.map", wenn::testing::open_map(20, 10));
  ASSERT_EQ(wenn("simulate --map " + (dir / "m.map").string() + " --goal 1 1 --out " +
                 (dir / "r.h5").string())
                .code,
            0);
  fs::create_symlink(dir / "m.map", dir / "link_to_map.h5");
  fs::create_hard_link(dir / "r.h5", dir / "hard_link_to_run.h5");
  fs::create_directory(dir / "figs");
  fs::copy_file(src, dir / "figs" / "path.png"); // a scenario under a figure's name
  const auto d = [&](const char* name) { return (dir / name).string(); };
  struct use {
    std::string args, expect;
  };
  const std::vector<use> uses = {
      {"simulate --map " + d("m.map") + " --goal 1 1 --out " + d("m.map"),
       d("m.map") + ": expected --out to name a file other than the --map it reads"},
      {"simulate --map " + d("m.map") + " --goal 1 1 --out " + d("link_to_map.h5"),
       d("link_to_map.h5") + ": expected --out to name a file other than the --map it reads"},
      {"plan " + d("s.ws") + " --out " + d("s.ws"),
       d("s.ws") + ": expected --out to name a file other than the scenario it reads"},
      {"plan " + d("s.ws") + " --out " + d("r2.h5") + " --figures " + d("s.ws"),
       d("s.ws") + ": expected --figures to name a file other than the scenario it reads"},
      {"plan " + d("figs/path.png") + " --out " + d("r2.h5") + " --figures " + d("figs"),
       d("figs") + ": expected --figures to name a folder that holds none of the command's "
                   "files, got the one scenario names"},
      {"replay " + d("r.h5") + " --cycle 3 --export " + d("r.h5"),
       d("r.h5") + ": expected --export to name a file other than the RUN.h5 it reads"},
      {"replay " + d("r.h5") + " --export " + d("hard_link_to_run.h5"),
       d("hard_link_to_run.h5") + ": expected --export to name a file other than the RUN.h5"},
      {"replay " + d("r.h5") + " --csv " + d("r.h5"),
       d("r.h5") + ": expected --csv to name a file other than the RUN.h5 it reads"},
  };
  std::map<fs::path, std::string> before;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) before[e.path()] = wenn::testing::slurp(e.path());
  for (const auto& u : uses) {
    SCOPED_TRACE(u.args);
    const auto r = wenn(u.args);
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(u.expect), std::string::npos) << r.err;
    for (const auto& [path, bytes] : before) {
      if (path.filename() != "stdout" && path.filename() != "stderr") {
        EXPECT_EQ(wenn::testing::slurp(path), bytes) << path;
      }
    }
    for (const auto& e : fs::recursive_directory_iterator(dir))
      EXPECT_TRUE(before.count(e.path()) || e.is_directory() || e.path().filename() == "stdout" ||
                  e.path().filename() == "stderr")
          << "left behind: " << e.path();
  }
}
