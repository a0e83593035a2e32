// `wenn simulate` end to end: the run file it writes reads back to the distances of an
// independent breadth-first search; bad input gets one line, exit code 2 and no file.
#include "wenn/engine/neighbourhood.hpp"
#include "wenn/maps/map_io.hpp"
#include "wenn/runfile/run_file.hpp"

#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

// Grid distances from the goal over the 8-neighbourhood (K = 2 in 2-D), -1 where the
// wave cannot go: a plain breadth-first search, independent of the engine.
std::vector<index_t> bfs_distances(const maps::occupancy_grid& g, index_t gx, index_t gy) {
  const index_t w = g.width, h = g.height;
  std::vector<index_t> dist(static_cast<std::size_t>(w * h), -1);
  std::deque<std::pair<index_t, index_t>> queue{{gx, gy}};
  dist[static_cast<std::size_t>(gx * h + gy)] = 0;
  while (!queue.empty()) {
    const auto [x, y] = queue.front();
    queue.pop_front();
    for (index_t dx = -1; dx <= 1; ++dx)
      for (index_t dy = -1; dy <= 1; ++dy) {
        const index_t nx = x + dx, ny = y + dy;
        if ((dx == 0 && dy == 0) || nx < 0 || ny < 0 || nx >= w || ny >= h || g.blocked(nx, ny))
          continue;
        auto& d = dist[static_cast<std::size_t>(nx * h + ny)];
        if (d >= 0) continue;
        d = dist[static_cast<std::size_t>(x * h + y)] + 1;
        queue.push_back({nx, ny});
      }
  }
  return dist;
}

} // namespace

TEST_F(simulate_cli, run_file_holds_the_breadth_first_distances) {
  write("in_map.map", random_map(61, 47, 3));
  const maps::occupancy_grid g = maps::read_map(dir / "in_map.map");
  const index_t h = g.height;
  const auto dist = bfs_distances(g, 1, 1);
  // The start: the reachable cell farthest from the goal, so "reached" means the wave
  // crossed the map.
  const auto far = std::max_element(dist.begin(), dist.end()) - dist.begin();
  const index_t sx = far / h, sy = far % h, far_dist = dist[static_cast<std::size_t>(far)];
  ASSERT_GT(far_dist, 20);
  // Wavefront k: the cells at distance k, ascending.
  std::vector<index_t> neurons, offsets{0};
  for (index_t k = 0; k <= far_dist; ++k) {
    for (index_t i = 0; i < static_cast<index_t>(dist.size()); ++i)
      if (dist[static_cast<std::size_t>(i)] == k) neurons.push_back(i);
    offsets.push_back(static_cast<index_t>(neurons.size()));
  }
  const neighbourhood hood(shape({g.width, g.height}), 2);

  for (const std::string mode : {"sweep", "event"}) {
    SCOPED_TRACE(mode);
    const fs::path out = dir / ("run_" + mode + ".h5");
    const auto r = wenn("simulate --map " + (dir / "in_map.map").string() + " --goal 1 1 --start " +
                        std::to_string(sx) + " " + std::to_string(sy) + " --mode " + mode +
                        " --threads 2 --neighbourhood 2 --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("reached, activation " + std::to_string(far_dist + 1)), std::string::npos)
        << r.out;
    const run_file_reader rd(out);
    EXPECT_NE(rd.command_line().find("simulate"), std::string::npos);
    const field_data d = rd.read_field("map");
    EXPECT_EQ(d.meta.dims, (std::vector<std::int64_t>{61, 47}));
    EXPECT_EQ(d.meta.mode, mode);
    EXPECT_EQ(d.meta.threads, 2);
    EXPECT_EQ(d.meta.neighbourhood_order, 2);
    EXPECT_EQ(d.meta.goal, (std::vector<std::int64_t>{1, 1}));
    EXPECT_EQ(d.meta.start, (std::vector<std::int64_t>{sx, sy}));
    EXPECT_EQ(d.occupancy, g.cells);
    EXPECT_EQ(d.meta.cycles, far_dist + 1);
    EXPECT_EQ(d.wavefront_neurons, neurons);
    EXPECT_EQ(d.wavefront_offsets, offsets);
    for (std::size_t i = 0; i < dist.size(); ++i) {
      // Activation = distance + 1 on the reachable set, 0 elsewhere; the adapted
      // connection (slot + 1, 0 for none) points at a neighbour one step nearer the goal
      // (none at the goal or off the set).
      ASSERT_EQ(d.activation[i], dist[i] + 1) << "cell " << i;
      const int slot = d.weights[i] - 1;
      if (dist[i] <= 0) {
        ASSERT_EQ(slot, -1) << "cell " << i;
        continue;
      }
      ASSERT_GE(slot, 0) << "cell " << i;
      ASSERT_LT(slot, hood.size()) << "cell " << i;
      const auto o = hood.offset(slot);
      const index_t x = static_cast<index_t>(i) / h + o[0], y = static_cast<index_t>(i) % h + o[1];
      ASSERT_EQ(dist[static_cast<std::size_t>(x * h + y)], dist[i] - 1) << "cell " << i;
    }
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
// file left either. The run stops itself after its first wavefront (WENN_STOP_AT), the
// SIGINT is sent there and delivered as it goes on, so it lands in the cycles for certain.
TEST_F(simulate_cli, interrupted_run_leaves_no_file) {
  write("in_open.map", wenn::testing::open_map(200, 200));
  for (const char* mode : {"sweep", "event"}) {
    SCOPED_TRACE(mode);
    wenn::testing::wenn_process p({"simulate", "--map", (dir / "in_open.map").string(), "--goal",
                                   "1", "1", "--mode", mode, "--threads", "1", "--out",
                                   (dir / "run.h5").string()},
                                  "wavefront=1", dir / "stderr");
    ASSERT_TRUE(p.wait_stopped()) << wenn::testing::slurp(dir / "stderr");
    p.signal_main_thread(SIGINT);
    p.resume();
    EXPECT_EQ(p.wait_exit(), 130) << wenn::testing::slurp(dir / "stderr");
    EXPECT_NE(wenn::testing::slurp(dir / "stderr").find("interrupted after 1 wavefronts"),
              std::string::npos)
        << wenn::testing::slurp(dir / "stderr");
    EXPECT_TRUE(leftovers().empty()) << leftovers().front();
  }
}

// Logging: nothing on stderr by default and the summary as it was; -v adds info lines on
// stderr (the command line among them) and leaves stdout alone; -vv and
// WENN_LOG_LEVEL=debug add the run-file writer's debug lines; a bad WENN_LOG_LEVEL is
// bad input.
TEST_F(simulate_cli, logs_go_to_stderr_only_when_asked) {
  write("in_map.map", random_map(30, 20, 5));
  const std::string args = "simulate --map " + (dir / "in_map.map").string() +
                           " --goal 1 1 --start 1 1 --out " + (dir / "run.h5").string();
  // The summary's lines without their timings, which differ from run to run.
  auto summary = [](const std::string& out) {
    std::istringstream in(out);
    std::string kept;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("  wall time", 0) != 0 && line.rfind("  updates", 0) != 0) kept += line + "\n";
    return kept;
  };
  const auto quiet = wenn(args);
  ASSERT_EQ(quiet.code, 0) << quiet.err;
  EXPECT_EQ(quiet.err, "");
  std::vector<std::string> prefixes;
  std::istringstream in(quiet.out);
  for (std::string line; std::getline(in, line);) prefixes.push_back(line.substr(0, 13));
  EXPECT_EQ(prefixes, (std::vector<std::string>{"wenn simulate", "  neurons    ", "  cycles     ",
                                                "  start      ", "  wall time  ", "  updates    ",
                                                "  run file   "}));

  const auto verbose = wenn(args + " -v");
  ASSERT_EQ(verbose.code, 0) << verbose.err;
  EXPECT_EQ(summary(verbose.out), summary(quiet.out));
  EXPECT_NE(verbose.err.find("wenn: [info] wenn "), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find(args), std::string::npos) << verbose.err;
  EXPECT_NE(verbose.err.find("[info] simulate done"), std::string::npos) << verbose.err;
  EXPECT_EQ(verbose.err.find("[debug]"), std::string::npos) << verbose.err;

  const auto debug = wenn(args + " -vv");
  ASSERT_EQ(debug.code, 0) << debug.err;
  EXPECT_EQ(summary(debug.out), summary(quiet.out));
  EXPECT_NE(debug.err.find("[debug] run file writer: thread started"), std::string::npos)
      << debug.err;
  EXPECT_NE(debug.err.find("[debug] run file writer: thread finished"), std::string::npos)
      << debug.err;

  ::setenv("WENN_LOG_LEVEL", "debug", 1);
  const auto from_env = wenn(args);
  ::setenv("WENN_LOG_LEVEL", "loud", 1);
  const auto bad = wenn(args);
  ::unsetenv("WENN_LOG_LEVEL");
  EXPECT_EQ(from_env.code, 0) << from_env.err;
  EXPECT_NE(from_env.err.find("[debug] run file writer: thread started"), std::string::npos)
      << from_env.err;
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(std::count(bad.err.begin(), bad.err.end(), '\n'), 1) << bad.err;
  EXPECT_NE(bad.err.find("WENN_LOG_LEVEL is 'loud'"), std::string::npos) << bad.err;
}
