#pragma once
// What the command-line tests share: a fresh folder per test, running the `wenn`
// binary with its output captured, a `wenn` process caught at a named moment of its
// run, and random maps with a fixed seed.
#include "../test_temp_dir.hpp"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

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

/// A Moving AI map with no obstacle: the wave from any goal reaches every cell.
inline std::string open_map(int w, int h) {
  std::ostringstream s;
  s << "type octile\nheight " << h << "\nwidth " << w << "\nmap\n";
  for (int y = 0; y < h; ++y) s << std::string(static_cast<std::size_t>(w), '.') << "\n";
  return s.str();
}

/// `wenn ARGS` as a child of the test, stopped by itself at the moment `stop_at` names
/// (WENN_STOP_AT, wenn/engine/stop_point.hpp) so that the test acts at that exact point
/// of the run. Every wait is for the child's own state change (waitpid), never for time.
class wenn_process {
public:
  wenn_process(const std::vector<std::string>& args, const std::string& stop_at,
               const std::filesystem::path& err, const std::filesystem::path& out = "/dev/null") {
    std::vector<std::string> argv_s{WENN_BINARY};
    argv_s.insert(argv_s.end(), args.begin(), args.end());
    std::vector<std::string> env_s;
    for (char** e = environ; *e != nullptr; ++e)
      if (std::string(*e).rfind("WENN_STOP_AT=", 0) != 0) env_s.emplace_back(*e);
    if (!stop_at.empty()) env_s.push_back("WENN_STOP_AT=" + stop_at);
    std::vector<char*> argv, envp;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    for (auto& e : env_s) envp.push_back(e.data());
    envp.push_back(nullptr);
    const std::string out_s = out.string(), err_s = err.string();
    pid_ = ::fork();
    if (pid_ == 0) {
      // Only async-signal-safe calls between fork and exec.
      const int in = ::open("/dev/null", O_RDONLY);
      const int o = ::open(out_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int e = ::open(err_s.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in < 0 || o < 0 || e < 0) ::_exit(127);
      ::dup2(in, 0);
      ::dup2(o, 1);
      ::dup2(e, 2);
      ::execve(argv[0], argv.data(), envp.data());
      ::_exit(127);
    }
  }
  wenn_process(const wenn_process&) = delete;
  wenn_process& operator=(const wenn_process&) = delete;
  ~wenn_process() {
    if (pid_ > 0 && !ended_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  pid_t pid() const { return pid_; }
  /// Waits until the child stops at its moment (true) or ends without reaching it (false).
  bool wait_stopped() {
    int st = 0;
    if (::waitpid(pid_, &st, WUNTRACED) != pid_) return false;
    if (WIFSTOPPED(st)) return true;
    record(st);
    return false;
  }
  void signal(int sig) const { ::kill(pid_, sig); }
  /// Sends `sig` to the child's main thread (tgkill): a signal sent to the process goes
  /// to whichever of its threads (the steppers', the writer's) takes it first, whose
  /// handler may then run after the main thread has passed the check the test aims at.
  /// Sent while the child is stopped, it is handled on the main thread as it goes on,
  /// before the code after its moment runs.
  void signal_main_thread(int sig) const { ::syscall(SYS_tgkill, pid_, pid_, sig); }
  /// Continues a stopped child; a signal sent before is delivered first.
  void resume() const { ::kill(pid_, SIGCONT); }
  /// Waits for the child to end: its exit code, or 128 + the signal that ended it.
  int wait_exit() {
    while (!ended_) {
      int st = 0;
      if (::waitpid(pid_, &st, 0) != pid_) break;
      record(st);
    }
    return status_;
  }

private:
  void record(int st) {
    if (WIFEXITED(st) || WIFSIGNALED(st)) {
      ended_ = true;
      status_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    }
  }
  pid_t pid_ = -1;
  bool ended_ = false;
  int status_ = -1;
};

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
