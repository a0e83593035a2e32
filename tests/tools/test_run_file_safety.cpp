// What `wenn simulate` and `wenn plan` promise about the file asked for with --out, end to
// end: a write the system refuses (a file size limit, as a full disk would) is its own
// error with exit 5 and leaves nothing; a run killed with SIGKILL at any point leaves no
// file under the name asked for, or a complete one; two runs writing the same --out
// leave one complete file; Ctrl-C stops `plan` with exit 130 and no file. Moments are
// chosen by what the run shows (its temporary file, its size, its log lines), never by
// waiting a while.
#include "wenn/engine/run_file.hpp"

#include "cli_harness.hpp"

#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdlib>
#include <string>
#include <vector>

using namespace wenn;
namespace fs = std::filesystem;

namespace {

using wenn::testing::random_map;
using wenn::testing::slurp;

class run_file_safety : public wenn::testing::cli_test {
protected:
  // Runs a POSIX shell script (from a file, so that it needs no quoting); its exit status.
  // $W is wenn, $D the folder; `alive PID` is false once the process has ended (kill -0
  // still succeeds on a child that has exited and not been waited for).
  int shell(const std::string& script) const {
    write("in_script.sh", "W=" + std::string(WENN_BINARY) + "\nD=" + dir.string() +
                              "\nalive() { case \"$(cut -d' ' -f3 /proc/$1/stat 2> /dev/null)\" "
                              "in ''|Z|X) return 1;; esac; }\n" +
                              script);
    const int st = std::system(("sh " + (dir / "in_script.sh").string()).c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  }
  // A number the script wrote to $D/NAME.
  int number(const std::string& name) const { return std::atoi(slurp(dir / name).c_str()); }
  // After a SIGKILL: nothing under the name asked for, and nothing beside it but the
  // killed run's own temporary (out_pid), which is then removed for the next round.
  void expect_only_the_killed_temporary() const {
    EXPECT_FALSE(fs::exists(dir / "run.h5"));
    const std::string tmp = ".run.h5." + std::to_string(number("out_pid")) + ".tmp";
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
  // A 2-D plan of 500 x 500 cells whose field takes a good part of a second or more on
  // one thread: long enough for a signal to land in it.
  void write_big_scenario() const {
    write("in_big.ws", "Workspace:\n0 100\n0 100\nObstacles:\n1\nRectangle\n40 40\n60 40\n60 "
                       "60\n40 60\nRobot:\n1\nRectangle\n1 -0.5\n1 0.5\n-1 0.5\n-1 -0.5\nStart:\n5 "
                       "5 0\nGoal:\n95 95 0\nSettings:\nresolution 0.2\norientations 1\n"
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

// SIGKILL at moments along a run: once its temporary file exists, and as that file
// passes 1, 4, 7, 12 and 15 MiB (of about 16: the prefilled arrays, then the wavefronts,
// then the final arrays and the commit). A killed run leaves nothing under the name
// asked for (its temporary, .run.h5.PID.tmp, may stay: nothing can remove it); a run
// that finished before the kill left a complete file. Most kills must land, or this
// tests nothing.
TEST_F(run_file_safety, sigkill_at_any_moment_leaves_no_file_or_a_complete_one) {
  write("in_big.map", random_map(1200, 1200, 11));
  int killed = 0;
  for (const long bytes : {0L, 1L << 20, 4L << 20, 7L << 20, 12L << 20, 15L << 20}) {
    SCOPED_TRACE(bytes);
    const int code =
        shell("$W simulate --map $D/in_big.map --goal 1 1 --mode event --threads 1 --out $D/run.h5 "
              "> /dev/null 2> $D/out_stderr &\npid=$!\ntmp=$D/.run.h5.$pid.tmp\n"
              "while alive $pid; do\n"
              "  if [ -e $tmp ] && [ \"$(stat -c %s $tmp 2> /dev/null || echo -1)\" -ge " +
              std::to_string(bytes) +
              " ]; then kill -KILL $pid; break; fi\n"
              "  sleep 0.01\n"
              "done\n"
              "{ wait $pid; } 2> /dev/null\necho $? > $D/out_status\necho $pid > $D/out_pid\n");
    ASSERT_EQ(code, 0);
    const int status = number("out_status");
    if (status == 128 + SIGKILL) {
      ++killed;
      expect_only_the_killed_temporary();
    } else {
      EXPECT_EQ(status, 0) << slurp(dir / "out_stderr");
      const run_file_reader rd(dir / "run.h5");
      const field_data d = rd.read_field("map");
      EXPECT_EQ(static_cast<std::int64_t>(d.wavefront_offsets.size()), d.meta.cycles + 1);
      fs::remove(dir / "run.h5");
    }
  }
  EXPECT_GE(killed, 3);
}

// The same for `wenn plan`, killed as it enters each phase its -v log names.
TEST_F(run_file_safety, sigkill_in_each_plan_phase_leaves_no_file_or_a_complete_one) {
  write_big_scenario();
  int killed = 0;
  for (const char* phase : {"building the C-space", "simulating the field", "field done"}) {
    SCOPED_TRACE(phase);
    const int code =
        shell("$W plan $D/in_big.ws --threads 1 --out $D/run.h5 -v > /dev/null "
              "2> $D/out_stderr &\npid=$!\n"
              "while alive $pid; do\n"
              "  if grep -q '" +
              std::string(phase) +
              "' $D/out_stderr; then kill -KILL $pid; break; fi\n"
              "  sleep 0.01\n"
              "done\n"
              "{ wait $pid; } 2> /dev/null\necho $? > $D/out_status\necho $pid > $D/out_pid\n");
    ASSERT_EQ(code, 0);
    const int status = number("out_status");
    if (status == 128 + SIGKILL) {
      ++killed;
      expect_only_the_killed_temporary();
    } else {
      EXPECT_EQ(status, 0) << slurp(dir / "out_stderr");
      const run_file_reader rd(dir / "run.h5");
      EXPECT_TRUE(rd.read_path("robot_1", "holonomic").has_value());
      fs::remove(dir / "run.h5");
    }
  }
  EXPECT_GE(killed, 2);
}

// Two runs writing the same --out at once, made to overlap for certain: run A is stopped
// (SIGSTOP) once its temporary file exists, run B then writes the same name from start to
// end, and A goes on. B's file was complete while A wrote; A's rename came last, so A's
// complete file is what is left, and nothing else.
TEST_F(run_file_safety, two_runs_writing_one_out_leave_one_complete_file) {
  write("in_big.map", random_map(800, 800, 7));
  const int code =
      shell("$W simulate --map $D/in_big.map --goal 1 1 --mode sweep --threads 1 --out $D/run.h5 "
            "> /dev/null 2> $D/out_a_stderr &\na=$!\n"
            "while alive $a && [ ! -e $D/.run.h5.$a.tmp ]; do sleep 0.01; done\n"
            "kill -STOP $a\n"
            "[ -e $D/.run.h5.$a.tmp ] && echo 1 > $D/out_a_was_writing\n"
            "$W simulate --map $D/in_big.map --goal 5 5 --mode event --out $D/run.h5 > /dev/null "
            "2> $D/out_b_stderr\necho $? > $D/out_b_status\n"
            "cp $D/run.h5 $D/out_b.h5\n"
            "kill -CONT $a\nwait $a\necho $? > $D/out_a_status\n");
  ASSERT_EQ(code, 0);
  ASSERT_EQ(number("out_a_was_writing"), 1) << "run A finished before it was stopped";
  EXPECT_EQ(number("out_b_status"), 0) << slurp(dir / "out_b_stderr");
  EXPECT_EQ(number("out_a_status"), 0) << slurp(dir / "out_a_stderr");
  const field_data b = run_file_reader(dir / "out_b.h5").read_field("map");
  EXPECT_EQ(b.meta.goal, (std::vector<std::int64_t>{5, 5}));
  const field_data a = run_file_reader(dir / "run.h5").read_field("map");
  EXPECT_EQ(a.meta.goal, (std::vector<std::int64_t>{1, 1}));
  EXPECT_EQ(leftovers(), std::vector<std::string>{"run.h5"});
  const auto v = wenn("verify " + (dir / "run.h5").string());
  EXPECT_EQ(v.code, 0) << v.err;
}

// Ctrl-C stops `wenn plan` as it stops `wenn simulate`: exit 130, a line saying so, and
// no file, whether it lands while the C-space is built or while the field runs.
TEST_F(run_file_safety, ctrl_c_stops_plan_with_exit_130_and_no_file) {
  write_big_scenario();
  for (const char* phase : {"building the C-space", "simulating the field"}) {
    SCOPED_TRACE(phase);
    const int code = shell("$W plan $D/in_big.ws --threads 1 --out $D/run.h5 -v > /dev/null "
                           "2> $D/out_stderr &\npid=$!\n"
                           "while alive $pid && ! grep -q '" +
                           std::string(phase) +
                           "' $D/out_stderr; do sleep 0.01; done\n"
                           "kill -INT $pid\nwait $pid\necho $? > $D/out_status\n");
    ASSERT_EQ(code, 0);
    EXPECT_EQ(number("out_status"), 130) << slurp(dir / "out_stderr");
    EXPECT_NE(slurp(dir / "out_stderr").find("wenn: interrupted; no run file written"),
              std::string::npos)
        << slurp(dir / "out_stderr");
    EXPECT_TRUE(leftovers().empty()) << join(leftovers());
  }
}

} // namespace
