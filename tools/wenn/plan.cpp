// `wenn plan SCENARIO --out RUN.h5 [--mode sweep|event] [--threads N] [--figures DIR]
//  [--compress none|lz4]`:
// the holonomic planner of section 4.6.1 for every robot of a scenario, each robot's
// field and path written to the run file; for car-like robots also the Reeds-Shepp path
// of section 4.6.2; several robots are then coordinated along their paths (section
// 4.6.3, coordinate.cpp).
#include "commands.hpp"
#include "coordinate.hpp"
#include "progress.hpp"

#include "wenn/runfile/run_file.hpp"
#include "wenn/scenario/scenario.hpp"
#include "wenn/tools/outputs.hpp"
#include "wenn/tools/plan_scenario.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <system_error>

extern char** environ;

#ifdef WENN_MPI
#include "wenn/tools/simulate_mpi.hpp"
#endif

#include <unistd.h>

namespace wenn::cli {
namespace {

double degrees(double rad) {
  return rad * 180.0 / std::numbers::pi;
}

// Runs argv[0] with the arguments as given and waits: its exit status, or -1 when it
// could not be started or did not exit normally.
int run_program(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The viewer, found beside this binary rather than at a path fixed when it was built, so
// that an installed tree (or a Debian package unpacked anywhere) finds its own copy:
// BIN/viewer in the build tree (a link to tools/viewer, made by CMake), or
// BIN/../share/wenn/viewer where `cmake --install` puts it. Empty when neither exists.
std::string viewer_script() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path bin = exe.parent_path();
  for (const auto& p :
       {bin / "viewer" / "wenn_view.py", bin / WENN_VIEWER_FROM_BIN / "wenn_view.py"})
    if (std::filesystem::is_regular_file(p, ec)) return p.lexically_normal().string();
  return {};
}

void print_pose(const char* what, const planning::snapped_pose& p, const kinematics::pose& asked,
                bool three_d) {
  std::printf("  %-6s (%.4g, %.4g, %.4g deg) -> cell %s at (%.4g, %.4g, %.4g deg)", what,
              asked.position.x(), asked.position.y(), degrees(asked.theta),
              tools::coords_text(p.coords).c_str(), p.x, p.y, degrees(p.theta));
  if (p.moved > 1e-12) std::printf(", moved %.3g", p.moved);
  if (three_d && p.turned_degrees != 0) std::printf(", turned %.3g deg", p.turned_degrees);
  std::printf("\n");
}

// Section 4.6.2's summary lines; false (after saying why) when no certified car-like
// path was found.
bool print_carlike(const tools::carlike_result& c) {
  const auto& opt = c.options;
  const auto& car = c.path;
  if (!c.status) {
    std::printf("  car    none (turning radius %.4g): %s\n", opt.radius, c.status.why().c_str());
    return false;
  }
  if (opt.certify == planning::carlike_options::certification::exact)
    std::printf("  car    turning radius %.4g, from the exact start to the exact goal; curves "
                "certified on the exact polygons, at least %.3g clear at every sample and %.3g "
                "between; rows every %.3g of arc length\n",
                opt.radius, opt.clearance, 0.5 * opt.clearance, opt.step);
  else
    std::printf("  car    turning radius %.4g, from the exact start to the exact goal; curves "
                "certified at every %.3g of arc length\n",
                opt.radius, opt.step);
  std::printf("  car    %d pieces, %.4g world units before shortcutting; after %d of %d "
              "shortcuts: %zu pieces, %.6g world units, %d reversals; %.3f s\n",
              car.pieces_before_shortcut, car.length_before_shortcut, car.shortcuts,
              opt.shortcut_iterations, car.pieces.size(), car.length(), car.reversals(), c.seconds);
  std::printf("  car    %.4g world units in reverse; the thesis's splitting alone: ",
              car.reverse_length());
  if (car.length_of_splitting > 0)
    std::printf("%.4g world units", car.length_of_splitting);
  else
    std::printf("none (a holonomic step that no certified curve joins; the chain skips it)");
  if (opt.reverse_cost != 1 || opt.reversal_cost != 0)
    std::printf("; cost %.4g (reverse_cost %.4g, reversal_cost %.4g)",
                car.cost(opt.reverse_cost, opt.reversal_cost), opt.reverse_cost, opt.reversal_cost);
  std::printf("\n");
  std::printf("  car    words %s; %zu samples\n", car.words().c_str(), c.samples.size() / 4);
  return true;
}

// Ctrl-C: the writer, unwound, removes its temporary file.
int interrupted_exit() {
  std::fflush(stdout);
  std::fprintf(stderr, "\nwenn: interrupted; no run file written\n");
  return exit_interrupted;
}

// The command line's side of the planning loop: the progress line and Ctrl-C, and each
// phase's summary on stdout as it is done.
class plan_printer : public tools::plan_observer {
#ifdef WENN_MPI
  // A field's progress line over ranks (rank 0 prints it).
  static std::function<bool(const cycle_report&)> progress_of(index_t free) {
    auto line = std::make_shared<progress_line>(free);
    return [line](const cycle_report& r) { return line->update(r.wavefronts, r.active); };
  }
#endif

public:
  plan_printer(const plan_args& a, const planning::problem& pr, stepper_mode mode)
      : a_(a), pr_(pr), mode_(mode) {}

  tools::field_runner runner() override {
    return run_with_progress;
  }
  bool interrupted() override {
    return cli::interrupted.load();
  }
#ifdef WENN_MPI
  tools::robot_solver robot_field_solver() override {
    // Over ranks: each rank holds its slab of each robot's field.
    if (world_size() > 1)
      return tools::robot_slab_solver(comm_, progress_of,
                                      [](const std::exception& e) { return exit_code_of(e); });
    return tools::solve_robot_here();
  }
  tools::group_solver coordination_solver() override {
    // Over ranks: each rank holds its slab of the coordination space.
    if (world_size() > 1)
      return tools::slab_solver(comm_, progress_of,
                                [](const std::exception& e) { return exit_code_of(e); });
    return {tools::solve_group};
  }
#endif

  void robot_planned(const tools::robot_plan& p) override;
  void no_coordination() override {
    std::printf("wenn plan: %s, no coordination: not every robot has a path\n",
                a_.scenario.c_str());
  }
  void coordinated(const tools::coordination_plan& c) override {
    coordination_failed = print_coordination(c, pr_, mode_) != exit_ok;
  }

  bool coordination_failed = false; // said so on stderr already

private:
  const plan_args& a_;
  const planning::problem& pr_;
  stepper_mode mode_;
  std::size_t r_ = 0; // the robot being printed
#ifdef WENN_MPI
  mpi::communicator comm_;
#endif
};

void plan_printer::robot_planned(const tools::robot_plan& p) {
  const std::size_t r = r_++;
  const planning::cspace& cs = p.cs;
  const run_result& res = p.result;
  const index_t free = p.free_neurons;
  const auto& g = cs.grid;
  std::printf("wenn plan: %s, %s of %zu, holonomic\n", a_.scenario.c_str(), p.name.c_str(),
              pr_.robots.size());
  if (cs.three_d())
    std::printf("  grid   %lld x %lld x %lld (cell %.4g, %.4g deg), %lld neurons, %lld free\n",
                static_cast<long long>(g.nx), static_cast<long long>(g.ny),
                static_cast<long long>(g.ntheta), g.cell, degrees(g.dtheta),
                static_cast<long long>(cs.field_shape.size()), static_cast<long long>(free));
  else
    std::printf("  grid   %lld x %lld (cell %.4g, fixed theta %.4g deg), %lld neurons, %lld free\n",
                static_cast<long long>(g.nx), static_cast<long long>(g.ny), g.cell,
                degrees(g.theta0), static_cast<long long>(cs.field_shape.size()),
                static_cast<long long>(free));
  std::printf("  cells  free only if the robot is free over the whole cell box; %lld cells blocked "
              "that the centre test alone would have left free",
              static_cast<long long>(cs.blocked_by_box_only));
  if (cs.three_d())
    std::printf(" (each %.4g deg step covered by %d sub-angles, margin %.3g)", degrees(g.dtheta),
                cs.cover.sub_angles, cs.cover.margin);
  std::printf("\n");
  print_pose("start", cs.start, pr_.robots[r].start, cs.three_d());
  print_pose("goal", cs.goal, pr_.robots[r].goal, cs.three_d());
  std::printf("  field  %lld wavefronts, %s stepper, %d thread%s; C-space %.3f s, field %.3f s\n",
              static_cast<long long>(res.wavefronts), std::string(to_string(mode_)).c_str(),
              static_cast<int>(p.meta.threads), p.meta.threads == 1 ? "" : "s", p.cspace_seconds,
              p.field_seconds);

  if (!p.status) {
    std::printf("  path   none: %s\n", p.status.why().c_str());
    return;
  }
  std::printf("  path   %zu configurations, %zu steps, %.4g world units\n", p.cells.size(),
              p.cells.size() - 1, planning::path_length(p.rows));
  if (p.car) print_carlike(*p.car);
}

} // namespace

int plan(const plan_args& a, const std::string& command_line) {
  tools::refuse_writing_over({"--out", a.out}, {{"scenario", a.scenario}});
  tools::refuse_figures_over({"--figures", a.figures},
                             {{"scenario", a.scenario}, {"--out", a.out}});
  planning::problem pr;
#ifdef WENN_MPI
  // Over ranks every rank reads the scenario: one that cannot says so itself.
  if (world_size() > 1)
    tools::agree(
        mpi::communicator(), [](const std::exception& e) { return exit_code_of(e); },
        [&] { pr = scenario::read_problem(a.scenario); });
  else
#endif
    pr = scenario::read_problem(a.scenario);
  tools::plan_options opt;
  opt.mode = parse_stepper_mode(a.mode).value(); // CLI11 checked it
  opt.threads = a.threads;
  opt.out = a.out;
  opt.command_line = command_line;
  opt.file_options.compression =
      parse_wavefront_compression(a.compress).value(); // CLI11 checked it
  opt.max_memory = {a.max_memory, "--max-memory"};
  if (world_size() > 1) {
    // Over ranks every rank plans alike; rank 0 alone writes the file, prints and draws,
    // and removes its temporary file should mpirun end it (a rank died).
    if (world_rank() != 0) {
      opt.out.clear();
      if (!std::freopen("/dev/null", "w", stdout)) return exit_internal;
    }
#ifdef WENN_MPI
    else {
      tools::remove_on_termination(temporary_path_for(a.out, ::getpid()));
    }
#endif
  }
#ifdef WENN_MPI
  // The robots' memory guard on every rank, agreeing: a rank whose machine refuses says so.
  if (world_size() > 1)
    tools::agree(
        mpi::communicator(), [](const std::exception& e) { return exit_code_of(e); },
        [&] { tools::check_plan_memory(pr, opt.max_memory); });
#endif
  plan_printer printer(a, pr, opt.mode);
  const auto t_all = std::chrono::steady_clock::now();
  const tools::scenario_plan result = tools::plan_scenario(pr, opt, printer);
  if (result.cancelled) return interrupted_exit();
  std::printf("  run file %s (%.3f s in all)\n", a.out.c_str(),
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t_all).count());

  if (!a.figures.empty() && world_rank() == 0) {
    std::fflush(stdout); // our summary first, then the viewer's lines
    // An argument vector, no shell: a folder named "a'b $(touch x)" is just a name.
    const std::string viewer = viewer_script();
    if (viewer.empty()) {
      std::fprintf(stderr, "wenn: the figures could not be drawn: the viewer is not beside the"
                           " wenn binary (viewer/ or " WENN_VIEWER_FROM_BIN "/)\n");
      return exit_internal;
    }
    const std::vector<std::string> argv = {"/usr/bin/python3", viewer, "figures", a.out, "--out",
                                           a.figures};
    if (const int st = run_program(argv); st != 0) {
      std::fprintf(stderr, "wenn: the figures could not be drawn (%s figures exited with %d)\n",
                   viewer.c_str(), st);
      return exit_internal;
    }
  }
  if (const int failures = result.failures; failures > 0) {
    std::fprintf(stderr,
                 "wenn: no path for %d robot%s; the run file holds the field%s to look at why\n",
                 failures, failures == 1 ? "" : "s", failures == 1 ? "" : "s");
    return exit_no_path;
  }
  return printer.coordination_failed ? exit_no_path : exit_ok;
}

} // namespace wenn::cli
