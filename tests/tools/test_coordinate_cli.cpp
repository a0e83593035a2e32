// `wenn plan` on scenarios with several robots (section 4.6.3): the coordination field,
// the resampled paths and /schedule in the run file, checked with exact polygon tests at
// and between steps; the documented failures (exit 3, the robots named); the memory
// guard for a coordination space too large (exit 2, no file); verify and replay.
#include "wenn/geometry/geometry.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/tools/paths.hpp"

#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <numbers>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

class coordinate_cli : public wenn::testing::cli_test {};

const geometry::polygon unit_square = {{.5, -.5}, {.5, .5}, {-.5, .5}, {-.5, -.5}};

// The Robots section of two unit squares.
const std::string two_squares = std::string("Robots:\n2\n") +
                                "Rectangle\n.5 -.5\n.5 .5\n-.5 .5\n-.5 -.5\n"
                                "Rectangle\n.5 -.5\n.5 .5\n-.5 .5\n-.5 -.5\n";

// Two unit squares crossing at right angles through the middle of an open room.
const std::string crossing = "Workspace:\n0 12\n0 12\nObstacles:\n0\n" + two_squares + R"(Start:
2 6 0
6 2 0
Goal:
10 6 0
6 10 0
Settings:
resolution 0.5
protective_layer 0
coordination polygons
)";

struct stored_schedule {
  std::vector<double> poses;   // T x R x 3
  std::vector<double> samples; // T x R
  std::size_t T = 0, R = 0;
};

stored_schedule read_schedule(const fs::path& run) {
  const run_file_reader rd(run);
  stored_schedule s;
  const auto poses = rd.read_array("schedule");
  const auto samples = rd.read_array("schedule_samples");
  EXPECT_TRUE(poses && samples);
  if (!poses || !samples) return s;
  EXPECT_EQ(poses->second.size(), 3u);
  EXPECT_EQ(poses->second[2], 3u);
  s.T = poses->second[0];
  s.R = poses->second[1];
  EXPECT_EQ(samples->second, (std::vector<std::uint64_t>{s.T, s.R}));
  s.poses = poses->first;
  s.samples = samples->first;
  return s;
}

TEST_F(coordinate_cli, two_robots_crossing_are_scheduled_apart_at_and_between_steps) {
  write("cross.ws", crossing);
  const fs::path run = dir / "cross.h5";
  const auto r =
      wenn("plan " + (dir / "cross.ws").string() + " --mode event --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  for (const char* part : {"coordination of 2 robots", "makespan", "robot_1  path", "robot_2  path",
                           "waits", "exact polygons"})
    EXPECT_NE(r.out.find(part), std::string::npos) << part << "\n" << r.out;
  const run_file_reader rd(run);
  EXPECT_EQ(rd.field_names(), (std::vector<std::string>{"coordination", "robot_1", "robot_2"}));
  const auto field = rd.read_field("coordination");
  EXPECT_EQ(field.meta.axes, "robot_1,robot_2");
  const auto s = read_schedule(run);
  ASSERT_EQ(s.R, 2u);
  ASSERT_GE(s.T, 2u);
  std::vector<std::vector<double>> paths;
  for (const char* robot : {"robot_1", "robot_2"})
    paths.push_back(wenn::tools::read_path(rd, robot, "coordination").value());
  // The field's axes are the robots' cells: runs of consecutive samples from the first
  // to the last, fewer than the samples (one cell for each stretch where the two robots
  // cannot meet).
  for (std::size_t a = 0; a < 2; ++a) {
    const auto cells =
        wenn::tools::read_path(rd, a ? "robot_2" : "robot_1", "coordination_cells").value();
    ASSERT_EQ(cells.size() % 2, 0u);
    EXPECT_EQ(field.meta.dims[a], static_cast<std::int64_t>(cells.size() / 2));
    EXPECT_LT(cells.size() / 2, paths[a].size() / 3);
    EXPECT_EQ(cells.front(), 0);
    EXPECT_EQ(cells.back(), paths[a].size() / 3 - 1.0);
    for (std::size_t c = 2; c < cells.size(); c += 2) EXPECT_EQ(cells[c], cells[c - 1] + 1);
  }
  // The schedule's poses are the paths' samples; each robot advances or waits.
  int waits = 0;
  for (std::size_t t = 0; t < s.T; ++t)
    for (std::size_t a = 0; a < 2; ++a) {
      const auto i = static_cast<std::size_t>(s.samples[t * 2 + a]);
      for (int c = 0; c < 3; ++c)
        EXPECT_EQ(s.poses[(t * 2 + a) * 3 + c], paths[a][3 * i + c]) << t << " " << a;
      if (t == 0) {
        EXPECT_EQ(i, 0u);
        continue;
      }
      const double d = s.samples[t * 2 + a] - s.samples[(t - 1) * 2 + a];
      EXPECT_TRUE(d == 0 || d == 1) << t;
      waits += d == 0 && i + 1 < paths[a].size() / 3;
    }
  EXPECT_EQ(s.samples[(s.T - 1) * 2], paths[0].size() / 3 - 1.0);
  EXPECT_EQ(s.samples[(s.T - 1) * 2 + 1], paths[1].size() / 3 - 1.0);
  EXPECT_GT(waits, 0) << "crossing at the same speed, one of them must wait";
  // Exact polygons at every step and at 7 points on the way to the next (a holonomic
  // motion: straight between samples, at a fixed orientation here).
  for (std::size_t t = 0; t + 1 < s.T; ++t)
    for (int q = 0; q < 8; ++q) {
      std::vector<geometry::polygon> at;
      for (std::size_t a = 0; a < 2; ++a) {
        const double* p0 = &s.poses[(t * 2 + a) * 3];
        const double* p1 = &s.poses[((t + 1) * 2 + a) * 3];
        const double u = q / 8.0;
        at.push_back(geometry::place(unit_square, p0[0] + u * (p1[0] - p0[0]),
                                     p0[1] + u * (p1[1] - p0[1]), p0[2]));
      }
      ASSERT_FALSE(geometry::intersects(at[0], at[1])) << "step " << t << " + " << q << "/8";
    }
  // The same schedule from the sweep stepper; the file verifies and replays.
  const fs::path sweep = dir / "cross_sweep.h5";
  ASSERT_EQ(wenn("plan " + (dir / "cross.ws").string() + " --out " + sweep.string()).code, 0);
  EXPECT_EQ(read_schedule(sweep).poses, s.poses);
  const auto v = wenn("verify " + run.string());
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  EXPECT_NE(v.out.find("verified: coordination"), std::string::npos) << v.out;
  const auto rp = wenn("replay " + run.string() + " --field coordination --cycle 3");
  EXPECT_EQ(rp.code, 0) << rp.out << rp.err;
  EXPECT_NE(rp.out.find("robot_1, robot_2"), std::string::npos) << rp.out;
}

// Every pair of robots' squares apart at every step of a stored schedule and at `between`
// points on the way to the next (holonomic paths at a fixed orientation: straight between
// samples), by exact polygon tests; pairs whose squares' bounding circles are apart over
// a whole step are passed over. Returns the first overlap, empty when none.
std::string first_overlap(const stored_schedule& s, double side, int between = 4) {
  const double h = side / 2;
  const geometry::polygon square = {{h, -h}, {h, h}, {-h, h}, {-h, -h}};
  const std::size_t R = s.R;
  auto pose = [&](std::size_t t, std::size_t a) { return &s.poses[(t * R + a) * 3]; };
  for (std::size_t t = 0; t + 1 < s.T; ++t)
    for (std::size_t a = 0; a < R; ++a)
      for (std::size_t b = a + 1; b < R; ++b) {
        const double *a0 = pose(t, a), *a1 = pose(t + 1, a), *b0 = pose(t, b), *b1 = pose(t + 1, b);
        // Each centre moves at most its step; the squares reach h * sqrt(2) from them.
        const double reach = std::hypot(a1[0] - a0[0], a1[1] - a0[1]) +
                             std::hypot(b1[0] - b0[0], b1[1] - b0[1]) + 2 * h * std::sqrt(2.0);
        if (std::hypot(a0[0] - b0[0], a0[1] - b0[1]) > reach + 1e-9) continue;
        for (int q = 0; q <= between; ++q) {
          const double u = static_cast<double>(q) / between;
          auto at = [&](const double* p0, const double* p1) {
            return geometry::place(square, p0[0] + u * (p1[0] - p0[0]), p0[1] + u * (p1[1] - p0[1]),
                                   p0[2]);
          };
          if (geometry::intersects(at(a0, a1), at(b0, b1)))
            return "robot_" + std::to_string(a + 1) + " and robot_" + std::to_string(b + 1) +
                   " overlap at step " + std::to_string(t) + " + " + std::to_string(q) + "/" +
                   std::to_string(between);
        }
      }
  return {};
}

// Issue 25's scale targets: 4 robots of the thesis's size all crossing, 10 in a ring each
// going to the next one's start (one group of ten), 100 in a warehouse (40 small groups).
TEST_F(coordinate_cli, the_scale_scenarios_are_coordinated_in_groups_and_kept_apart) {
  const struct {
    const char* file;
    double side;
    std::size_t robots;
    const char* groups;
  } cases[] = {{"scale4.ws", 5, 4, "groups   1 of robots that can meet"},
               {"ring10.ws", 5, 10, "groups   1 of robots that can meet"},
               {"warehouse100.ws", 2, 100, "groups   40 of robots that can meet"}};
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const fs::path run = dir / (std::string(c.file) + ".h5");
    const auto r = wenn("plan " + (fs::path(WENN_SOURCE_DIR) / "scenarios" / c.file).string() +
                        " --mode event --out " + run.string());
    ASSERT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find(c.groups), std::string::npos) << r.out;
    const auto s = read_schedule(run);
    ASSERT_EQ(s.R, c.robots);
    // Every robot from its first sample to its last, a sample a step at most.
    const run_file_reader rd(run);
    for (std::size_t a = 0; a < s.R; ++a) {
      const auto path =
          wenn::tools::read_path(rd, "robot_" + std::to_string(a + 1), "coordination").value();
      ASSERT_EQ(s.samples[a], 0);
      ASSERT_EQ(s.samples[(s.T - 1) * s.R + a], path.size() / 3 - 1.0);
      for (std::size_t t = 1; t < s.T; ++t) {
        const double d = s.samples[t * s.R + a] - s.samples[(t - 1) * s.R + a];
        ASSERT_TRUE(d == 0 || d == 1) << a << " at " << t;
      }
    }
    EXPECT_EQ(first_overlap(s, c.side), "");
    if (std::string(c.file) == "scale4.ws") {
      // The check sees an overlap where there is one: every robot driving on without
      // waiting meets another in the middle.
      stored_schedule lockstep = s;
      std::vector<std::vector<double>> paths;
      std::size_t longest = 0;
      for (std::size_t a = 0; a < s.R; ++a) {
        paths.push_back(
            wenn::tools::read_path(rd, "robot_" + std::to_string(a + 1), "coordination").value());
        longest = std::max(longest, paths.back().size() / 3);
      }
      lockstep.T = longest;
      lockstep.poses.clear();
      for (std::size_t t = 0; t < longest; ++t)
        for (const auto& p : paths) {
          const std::size_t i = std::min(t, p.size() / 3 - 1);
          lockstep.poses.insert(lockstep.poses.end(), {p[3 * i], p[3 * i + 1], p[3 * i + 2]});
        }
      EXPECT_NE(first_overlap(lockstep, c.side), "");
    }
  }
  // The ring's robots go largely at once, not one after another: the makespan is well
  // under the sum of their paths' samples.
  {
    const auto s = read_schedule(dir / "ring10.ws.h5");
    const run_file_reader rd(dir / "ring10.ws.h5");
    double samples = 0;
    for (std::size_t a = 0; a < s.R; ++a)
      samples += wenn::tools::read_path(rd, "robot_" + std::to_string(a + 1), "coordination")
                     .value()
                     .size() /
                 3;
    EXPECT_LT(static_cast<double>(s.T - 1), samples / 4);
  }
  // The ring's 10-D field verifies against its re-simulation, and so do the warehouse's
  // 40 group fields (coordination_1 .. coordination_40, each with its robots as axes),
  // which replay names.
  const auto v = wenn("verify " + (dir / "ring10.ws.h5").string());
  EXPECT_EQ(v.code, 0) << v.out << v.err;
  const auto vw = wenn("verify " + (dir / "warehouse100.ws.h5").string());
  EXPECT_EQ(vw.code, 0) << vw.out << vw.err;
  for (const char* field : {"verified: coordination_1 (", "verified: coordination_40 ("})
    EXPECT_NE(vw.out.find(field), std::string::npos) << field << "\n" << vw.out;
  const auto rp = wenn("replay " + (dir / "warehouse100.ws.h5").string() +
                       " --field coordination_40 --cycle 5");
  EXPECT_EQ(rp.code, 0) << rp.out << rp.err;
  EXPECT_NE(rp.out.find("(robot_99, robot_100)"), std::string::npos) << rp.out;
}

TEST_F(coordinate_cli, a_group_over_coordination_cells_even_at_a_cell_a_stretch_is_refused) {
  // The ring of ten at one cell a stretch has 3^10 = 59049 cells at least.
  std::ifstream in(fs::path(WENN_SOURCE_DIR) / "scenarios/ring10.ws");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  write("ring.ws", text + "coordination_cells 1000\n");
  const fs::path run = dir / "ring.h5";
  const auto r = wenn("plan " + (dir / "ring.ws").string() + " --mode event --out " + run.string());
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* part : {"ring.ws", "coordination space of 10 robots", "coordination_cells 1000"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << "\n" << r.err;
  EXPECT_FALSE(fs::exists(run));
}

TEST_F(coordinate_cli, robots_swapping_places_in_a_corridor_exit_3_naming_both) {
  write("swap.ws", "Workspace:\n0 20\n0 1.6\nObstacles:\n0\n" + two_squares + R"(Start:
2 0.8 0
18 0.8 0
Goal:
18 0.8 0
2 0.8 0
Settings:
resolution 0.2
protective_layer 0
)");
  const fs::path run = dir / "swap.h5";
  const auto r = wenn("plan " + (dir / "swap.ws").string() + " --mode event --out " + run.string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("robot_1 and robot_2 block each other for good"), std::string::npos)
      << r.err;
  EXPECT_NE(r.out.find("schedule none"), std::string::npos) << r.out;
  // The run file keeps every field, to look at why; no schedule.
  const run_file_reader rd(run);
  EXPECT_EQ(rd.field_names(), (std::vector<std::string>{"coordination", "robot_1", "robot_2"}));
  EXPECT_FALSE(rd.read_array("schedule").has_value());
}

TEST_F(coordinate_cli, the_bundled_corridor_swap_of_thesis_sized_robots_fails_naming_both) {
  const fs::path run = dir / "swap.h5";
  const auto r =
      wenn("plan " + (fs::path(WENN_SOURCE_DIR) / "scenarios/corridor_swap.ws").string() +
           " --mode event --out " + run.string());
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_NE(r.err.find("robot_1 and robot_2 block each other for good"), std::string::npos)
      << r.err;
}

TEST_F(coordinate_cli, coordination_off_plans_each_robot_alone) {
  std::string text = crossing;
  text.replace(text.find("coordination polygons"), 21, "coordination off");
  write("alone.ws", text);
  const fs::path run = dir / "alone.h5";
  const auto r =
      wenn("plan " + (dir / "alone.ws").string() + " --mode event --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.find("coordination of"), std::string::npos) << r.out;
  const run_file_reader rd(run);
  EXPECT_EQ(rd.field_names(), (std::vector<std::string>{"robot_1", "robot_2"}));
  EXPECT_FALSE(rd.read_array("schedule").has_value());
}

TEST_F(coordinate_cli, a_coordination_space_over_the_memory_limit_is_refused_before_it_is_made) {
  const fs::path run = dir / "big.h5";
  const auto r = wenn("plan " + (fs::path(WENN_SOURCE_DIR) / "scenarios/case5.ws").string() +
                      " --mode event --max-memory 64M --out " + run.string());
  // (case5.ws takes the fine axes: 190 x 217 x 219 cells.)
  EXPECT_EQ(r.code, 2) << r.out << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const char* part :
       {"case5.ws", "coordination space of 3 robots", "--max-memory", "coordination_spacing"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << "\n" << r.err;
  // Nothing under the name asked for, and no temporary left beside it.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename() != "stdout" && e.path().filename() != "stderr")
      left.push_back(e.path().filename().string());
  EXPECT_TRUE(left.empty()) << left.front();
}

TEST_F(coordinate_cli, case8_is_coordinated_and_every_robot_ends_at_its_goal) {
  const fs::path run = dir / "case8.h5";
  const auto r = wenn("plan " + (fs::path(WENN_SOURCE_DIR) / "scenarios/case8.ws").string() +
                      " --mode event --out " + run.string());
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("coordination of 3 robots"), std::string::npos) << r.out;
  const auto s = read_schedule(run);
  ASSERT_EQ(s.R, 3u);
  const double goals[3][2] = {{70, 80}, {45, 30}, {20, 80}};
  for (std::size_t a = 0; a < 3; ++a) {
    EXPECT_EQ(s.poses[((s.T - 1) * 3 + a) * 3], goals[a][0]);
    EXPECT_EQ(s.poses[((s.T - 1) * 3 + a) * 3 + 1], goals[a][1]);
  }
}

} // namespace
