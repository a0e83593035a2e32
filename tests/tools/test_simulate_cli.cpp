// `wenn simulate` end to end: the run file it writes reads back (through the reader
// replay uses) to the arrays of an in-process simulation; bad input gets one line,
// exit code 2 and no file.
#include "wenn/engine/run_file.hpp"
#include "wenn/engine/stepper.hpp"
#include "wenn/maps/map_io.hpp"
#include "wenn/sapf/setup.hpp"

#include "cli_harness.hpp"

#include <gtest/gtest.h>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

using wenn::testing::random_map;

class simulate_cli : public wenn::testing::cli_test {
protected:
  // Everything in the folder but our own capture files and the inputs we wrote.
  std::vector<std::string> leftovers() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir)) {
      const auto n = e.path().filename().string();
      if (n != "stdout" && n != "stderr" && n.rfind("in_", 0) != 0) v.push_back(n);
    }
    return v;
  }
};

} // namespace

TEST_F(simulate_cli, run_file_reads_back_to_the_simulated_field) {
  write("in_map.map", random_map(61, 47, 3));
  const maps::occupancy_grid g = maps::read_map(dir / "in_map.map");
  // In-process reference: the same field through the engine directly.
  sapf::sapf_field f(shape({g.width, g.height}), 2);
  sapf::map_cspace(f, g.cells, 1 * g.height + 1);
  const execution_context ctx(1);
  wavefront_log log;
  run_options opt;
  opt.sink = &log;
  run(f, ctx, opt);

  for (const std::string mode : {"sweep", "event"}) {
    SCOPED_TRACE(mode);
    const fs::path out = dir / ("run_" + mode + ".h5");
    const auto r =
        wenn("simulate --map " + (dir / "in_map.map").string() + " --goal 1 1 --start 1 1 --mode " +
             mode + " --threads 2 --neighbourhood 2 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("reached, activation 1"), std::string::npos) << r.out;
    const run_file_reader rd(out);
    EXPECT_NE(rd.command_line().find("simulate"), std::string::npos);
    const field_data d = rd.read_field("map");
    EXPECT_EQ(d.meta.dims, (std::vector<std::int64_t>{61, 47}));
    EXPECT_EQ(d.meta.mode, mode);
    EXPECT_EQ(d.meta.threads, 2);
    EXPECT_EQ(d.meta.neighbourhood_order, 2);
    EXPECT_EQ(d.meta.goal, (std::vector<std::int64_t>{1, 1}));
    EXPECT_EQ(d.occupancy, g.cells);
    EXPECT_EQ(d.activation,
              std::vector<std::int32_t>(f.activation().begin(), f.activation().end()));
    EXPECT_EQ(d.weights, adapted_slots(f));
    EXPECT_EQ(d.meta.cycles, log.size());
    EXPECT_EQ(d.wavefront_neurons,
              std::vector<index_t>(log.neurons().begin(), log.neurons().end()));
    EXPECT_EQ(d.wavefront_offsets,
              std::vector<index_t>(log.offsets().begin(), log.offsets().end()));
  }
}

TEST_F(simulate_cli, unreachable_start_is_reported_not_an_error) {
  write("in_map.map", "type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n");
  const auto r = wenn("simulate --map " + (dir / "in_map.map").string() +
                      " --goal 0 0 --start 4 2 --out " + (dir / "run.h5").string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("not reached"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(dir / "run.h5"));
}

TEST_F(simulate_cli, bad_input_gets_one_line_exit_2_and_no_file) {
  write("in_map.map", "type octile\nheight 3\nwidth 5\nmap\n..@..\n..@..\n..@..\n");
  write("in_bad.map", "type octile\nheight 3\nwidth 5\nmap\n..@..\n..X..\n..@..\n");
  const std::string map = (dir / "in_map.map").string();
  const std::string out = " --out " + (dir / "run.h5").string();
  struct bad {
    std::string args, expect;
  };
  const std::vector<bad> cases = {
      {"simulate --map " + (dir / "in_missing.map").string() + " --goal 0 0" + out,
       "in_missing.map"},
      {"simulate --map " + (dir / "in_bad.map").string() + " --goal 0 0" + out, "in_bad.map:6"},
      {"simulate --map " + map + " --goal 5 0" + out, "off the map"},
      {"simulate --map " + map + " --goal 0 -1" + out, "off the map"},
      {"simulate --map " + map + " --goal 2 1" + out, "on an obstacle"},
      {"simulate --map " + map + " --goal 0 0 --start 2 2" + out, "on an obstacle"},
      {"simulate --map " + map + " --goal 0 0 --mode fast" + out, "mode"},
      {"simulate --map " + map + " --goal 0 0 --threads 0" + out, "threads"},
      {"simulate --map " + map + " --goal 0 0 --neighbourhood 3" + out, "neighbourhood"},
      {"simulate --map " + map + " --goal 0" + out, "goal"},
      {"simulate --map " + map + " --goal 0 0", "out"},
      {"simulate --map " + map + " --goal 0 0 --out " + (dir / "no_such_dir" / "run.h5").string(),
       "no_such_dir"},
      {"frobnicate", "frobnicate"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = wenn(c.args);
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << r.err;
    EXPECT_TRUE(leftovers().empty()) << "left behind: " << leftovers().front();
  }
}

// Ctrl-C between cycles: exit 130 and nothing under the name asked for, no temporary
// file left either. The field (1200 x 1200, sweep on one thread) takes seconds, the
// signal comes after 0.3 s.
TEST_F(simulate_cli, interrupted_run_leaves_no_file) {
  write("in_big.map", random_map(1200, 1200, 11));
  const std::string cmd =
      std::string(WENN_BINARY) + " simulate --map " + (dir / "in_big.map").string() +
      " --goal 1 1 --mode sweep --threads 1 --out " + (dir / "run.h5").string() +
      " > /dev/null 2> " + (dir / "stderr").string() +
      " & pid=$!; sleep 0.3; kill -INT $pid; wait $pid";
  const int st = std::system(("sh -c '" + cmd + "'").c_str());
  ASSERT_TRUE(WIFEXITED(st));
  EXPECT_EQ(WEXITSTATUS(st), 130) << wenn::testing::slurp(dir / "stderr");
  EXPECT_NE(wenn::testing::slurp(dir / "stderr").find("interrupted"), std::string::npos);
  EXPECT_TRUE(leftovers().empty()) << leftovers().front();
}
