// What `wenn simulate` and `wenn plan` promise about the file asked for with --out, end to
// end: a write the system refuses (a file size limit, as a full disk would) is its own
// error with exit 5 and leaves nothing; a run killed with SIGKILL at any point leaves no
// file under the name asked for, or a complete one; two runs writing the same --out
// leave one complete file; Ctrl-C stops `plan` with exit 130 and no file. Each run is
// caught at a named moment where it stops itself (WENN_STOP_AT, wenn/engine/stop_point.hpp)
// and the test acts then: no outcome depends on how fast the machine is.
#include "wenn/runfile/run_file.hpp"

#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

using wenn::testing::open_map;
using wenn::testing::random_map;
using wenn::testing::slurp;

class run_file_safety : public wenn::testing::cli_test {
protected:
  // Runs a POSIX shell script (from a file, so that it needs no quoting); its exit status.
  // $W is wenn, $D the folder.
  int shell(const std::string& script) const {
    write("in_script.sh", "W=" + std::string(WENN_BINARY) + "\nD=" + dir.string() + "\n" + script);
    const int st = std::system(("sh " + (dir / "in_script.sh").string()).c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  // After a SIGKILL: nothing under the name asked for, and nothing beside it but the
  // killed run's own temporary, which is then removed for the next round.
  void expect_only(const std::string& tmp) const {
    EXPECT_FALSE(fs::exists(dir / "run.h5"));
    for (const auto& n : leftovers()) EXPECT_EQ(n, tmp);
    fs::remove(dir / tmp);
  }
  // Everything in the folder but the test's own files (in_*, out_*, and the harness's
  // stdout and stderr).
  std::vector<std::string> leftovers() const {
    std::vector<std::string> v;
    for (const auto& e : fs::directory_iterator(dir)) {
      const auto n = e.path().filename().string();
      if (n.rfind("in_", 0) != 0 && n.rfind("out_", 0) != 0 && n != "stdout" && n != "stderr")
        v.push_back(n);
    }
    return v;
  }
  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += x + " ";
    return s;
  }
  // A 2-D plan of 250 x 250 cells around one obstacle, with a path.
  void write_plan_scenario() const {
    write("in_plan.ws",
          "Workspace:\n0 100\n0 100\nObstacles:\n1\nRectangle\n40 40\n60 40\n60 "
          "60\n40 60\nRobot:\n1\nRectangle\n1 -0.5\n1 0.5\n-1 0.5\n-1 -0.5\nStart:\n5 "
          "5 0\nGoal:\n95 95 0\nSettings:\nresolution 0.4\norientations 1\n"
          "neighbourhood 1\nprotective_layer 0\nkinematics holonomic\n");
  }
  fs::path case_file(int k) const {
    return fs::path(WENN_SOURCE_DIR) / "scenarios" / ("case" + std::to_string(k) + ".ws");
  }
};

// Past a file size limit the run file's writes fail with EFBIG, as they would with ENOSPC
// on a full disk: exit 5 and one line naming the file with the system's reason, and
// neither the file nor its temporary is left. SIGXFSZ keeps its default (which would kill
// the process): wenn ignores it itself. Both commands, since each drives the writer its
// own way.
TEST_F(run_file_safety, a_file_size_limit_is_a_write_error_and_leaves_no_file) {
  write("in_map.map", random_map(300, 300, 3));
  const std::string out = (dir / "run.h5").string();
  const std::vector<std::string> commands = {"simulate --map " + (dir / "in_map.map").string() +
                                                 " --goal 1 1 --out " + out,
                                             "plan " + case_file(3).string() + " --out " + out};
  for (const auto& args : commands) {
    SCOPED_TRACE(args);
    // Unlimited, the file is far larger than the limit below (64 blocks, which sh counts
    // as 512 bytes and some shells as 1 KiB).
    const auto full = wenn(args);
    ASSERT_EQ(full.code, 0) << full.err;
    ASSERT_GT(fs::file_size(out), 4u * 64 * 1024);
    fs::remove(out);

    const int code = shell("ulimit -f 64\nexec $W " + args + " > $D/out_stdout 2> $D/out_stderr\n");
    EXPECT_EQ(code, 5);
    EXPECT_EQ(slurp(dir / "out_stderr"), "wenn: cannot write " + out + ": File too large\n");
    EXPECT_TRUE(leftovers().empty()) << join(leftovers());
  }
}

// SIGKILL at each moment of a run (wenn/engine/stop_point.hpp): once its temporary file
// exists, once the field is begun (its arrays prefilled), after the first wavefront and
// half of them, once the field is finished (its final arrays queued for the writer
// thread), once the file is closed under its temporary name, and once it is renamed.
// Killed before the rename, a run leaves nothing under the name asked for (its
// temporary, .run.h5.PID.tmp, may stay: nothing can remove it); killed after it, a
// complete file. Every kill lands at its moment: the run stops itself there and waits.
TEST_F(run_file_safety, sigkill_at_any_moment_leaves_no_file_or_a_complete_one) {
  write("in_open.map", open_map(300, 200));
  const std::vector<std::string> args = {"simulate", "--map", (dir / "in_open.map").string(),
                                         "--goal",   "1",     "1",
                                         "--mode",   "event", "--threads",
                                         "1",        "--out", (dir / "run.h5").string()};
  // The run's own length, so that the moments below lie inside it.
  {
    wenn::testing::wenn_process full(args, "", dir / "out_stderr");
    ASSERT_EQ(full.wait_exit(), 0) << slurp(dir / "out_stderr");
  }
  const std::int64_t cycles = run_file_reader(dir / "run.h5").read_field("map").meta.cycles;
  ASSERT_GE(cycles, 100);
  fs::remove(dir / "run.h5");
  const std::vector<std::string> moments = {
      "run_file_created",  "field_begun",
      "wavefront=1",       "wavefront=" + std::to_string(cycles / 2),
      "field_finished",    "run_file_closed",
      "run_file_committed"};
  for (const auto& moment : moments) {
    SCOPED_TRACE(moment);
    wenn::testing::wenn_process p(args, moment, dir / "out_stderr");
    ASSERT_TRUE(p.wait_stopped()) << "the run ended before " << moment << ": "
                                  << slurp(dir / "out_stderr");
    const std::string tmp = ".run.h5." + std::to_string(p.pid()) + ".tmp";
    const bool committed = moment == "run_file_committed";
    EXPECT_EQ(fs::exists(dir / tmp), !committed);
    p.signal(SIGKILL);
    EXPECT_EQ(p.wait_exit(), 128 + SIGKILL);
    if (!committed) {
      expect_only(tmp);
    } else {
      const run_file_reader rd(dir / "run.h5");
      const field_data d = rd.read_field("map");
      EXPECT_EQ(d.meta.cycles, cycles);
      EXPECT_EQ(static_cast<std::int64_t>(d.wavefront_offsets.size()), d.meta.cycles + 1);
      EXPECT_EQ(leftovers(), std::vector<std::string>{"run.h5"});
      fs::remove(dir / "run.h5");
    }
  }
}

// The same for `wenn plan`, killed in each of its phases: the C-space, the field, its
// tenth wavefront, the descent, and the file closed but not yet renamed.
TEST_F(run_file_safety, sigkill_in_each_plan_phase_leaves_no_file) {
  write_plan_scenario();
  const std::vector<std::string> args = {"plan",  (dir / "in_plan.ws").string(), "--threads", "1",
                                         "--out", (dir / "run.h5").string()};
  for (const char* moment :
       {"plan_cspace", "plan_field", "wavefront=10", "plan_descent", "run_file_closed"}) {
    SCOPED_TRACE(moment);
    wenn::testing::wenn_process p(args, moment, dir / "out_stderr");
    ASSERT_TRUE(p.wait_stopped()) << "the run ended before " << moment << ": "
                                  << slurp(dir / "out_stderr");
    const std::string tmp = ".run.h5." + std::to_string(p.pid()) + ".tmp";
    EXPECT_TRUE(fs::exists(dir / tmp));
    p.signal(SIGKILL);
    EXPECT_EQ(p.wait_exit(), 128 + SIGKILL);
    expect_only(tmp);
  }
}

// Two runs writing the same --out at once, overlapping for certain: run A stops itself
// once its temporary file exists (and, in the second round, once that file is complete
// but not yet renamed), run B then writes the same name from start to end, and A goes
// on. B's file was complete while A wrote; A's rename came last, so A's complete file is
// what is left, and nothing else.
TEST_F(run_file_safety, two_runs_writing_one_out_leave_one_complete_file) {
  write("in_open.map", open_map(120, 80));
  const std::string out = (dir / "run.h5").string();
  for (const char* moment : {"run_file_created", "run_file_closed"}) {
    SCOPED_TRACE(moment);
    wenn::testing::wenn_process a({"simulate", "--map", (dir / "in_open.map").string(), "--goal",
                                   "1", "1", "--mode", "sweep", "--threads", "1", "--out", out},
                                  moment, dir / "out_a_stderr");
    ASSERT_TRUE(a.wait_stopped()) << slurp(dir / "out_a_stderr");
    EXPECT_TRUE(fs::exists(dir / (".run.h5." + std::to_string(a.pid()) + ".tmp")));
    const auto b = wenn("simulate --map " + (dir / "in_open.map").string() +
                        " --goal 5 5 --mode event --out " + out);
    EXPECT_EQ(b.code, 0) << b.err;
    const field_data fb = run_file_reader(out).read_field("map");
    EXPECT_EQ(fb.meta.goal, (std::vector<std::int64_t>{5, 5}));
    a.resume();
    EXPECT_EQ(a.wait_exit(), 0) << slurp(dir / "out_a_stderr");
    const field_data fa = run_file_reader(out).read_field("map");
    EXPECT_EQ(fa.meta.goal, (std::vector<std::int64_t>{1, 1}));
    EXPECT_EQ(leftovers(), std::vector<std::string>{"run.h5"});
    const auto v = wenn("verify " + out);
    EXPECT_EQ(v.code, 0) << v.err;
    fs::remove(out);
  }
}

// Ctrl-C stops `wenn plan` as it stops `wenn simulate`: exit 130, a line saying so, and
// no file, whether it lands while the C-space is built, as the field starts, or in the
// field's cycles. The run stops itself at the moment; the SIGINT sent then is delivered
// as it goes on.
TEST_F(run_file_safety, ctrl_c_stops_plan_with_exit_130_and_no_file) {
  write_plan_scenario();
  for (const char* moment : {"plan_cspace", "plan_field", "wavefront=10"}) {
    SCOPED_TRACE(moment);
    wenn::testing::wenn_process p({"plan", (dir / "in_plan.ws").string(), "--threads", "1", "--out",
                                   (dir / "run.h5").string()},
                                  moment, dir / "out_stderr");
    ASSERT_TRUE(p.wait_stopped()) << slurp(dir / "out_stderr");
    p.signal_main_thread(SIGINT);
    p.resume();
    EXPECT_EQ(p.wait_exit(), 130) << slurp(dir / "out_stderr");
    EXPECT_NE(slurp(dir / "out_stderr").find("wenn: interrupted; no run file written"),
              std::string::npos)
        << slurp(dir / "out_stderr");
    EXPECT_TRUE(leftovers().empty()) << join(leftovers());
  }
}

} // namespace
