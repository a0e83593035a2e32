#include "wenn/tools/plan.hpp"
#include "wenn/tools/paths.hpp"

#include "wenn/engine/stop_point.hpp"
#include "wenn/tools/memory.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wenn::tools {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Section 4.6.2: the holonomic path made drivable by Reeds-Shepp curves, then shortened.
carlike_result plan_carlike(run_file_writer* writer, const planning::problem& pr,
                            const robot_plan& p, std::size_t r) {
  carlike_result out;
  planning::carlike_options& opt = out.options;
  opt.radius = pr.settings.turning_radius;
  opt.step = planning::default_step(p.cs, opt.radius);
  opt.clearance = planning::default_clearance(p.cs.robot);
  opt.shortcut_iterations = pr.settings.shortcut_iterations;
  opt.reverse_cost = pr.settings.reverse_cost;
  opt.reversal_cost = pr.settings.reversal_cost;
  opt.seed = static_cast<std::uint64_t>(pr.settings.seed);
  const auto t0 = std::chrono::steady_clock::now();
  try {
    out.path = planning::to_carlike(p.cs, p.rows, pr.robots[r].start, pr.robots[r].goal, opt);
    out.seconds = seconds_since(t0);
    out.status = plan_status::of(out.path);
    if (!out.status) return out;
    out.samples = planning::sample_rows(out.path, opt.step);
  } catch (const input_error& e) {
    // The sampler refuses a step too fine for memory before allocating; the step comes
    // from the scenario's turning_radius and resolution, so the message names them.
    char what[200];
    if (opt.certify == planning::carlike_options::certification::exact)
      std::snprintf(what, sizeof what,
                    ": %s's car-like path at turning_radius %.4g, certified on the exact "
                    "polygons and sampled every %.4g of arc length: ",
                    p.name.c_str(), opt.radius, opt.step);
    else
      std::snprintf(what, sizeof what,
                    ": %s's car-like path at turning_radius %.4g, certified every %.4g of arc "
                    "length: ",
                    p.name.c_str(), opt.radius, opt.step);
    throw input_error(pr.source + what + e.what() +
                      "; a larger turning_radius or resolution gives a coarser step");
  }
  if (writer)
    write_path(*writer, p.name, "carlike", out.samples,
               {{"motion", std::string(planning::carlike_motion)},
                {"words", out.path.words()},
                {"pieces", std::to_string(out.path.pieces.size())},
                {"turning_radius", std::to_string(opt.radius)},
                {"step", std::to_string(opt.step)}},
               4);
  return out;
}

} // namespace

field_meta robot_field_meta(const planning::cspace& cs, stepper_mode mode, int threads) {
  const shape& s = cs.field_shape;
  field_meta m = make_field_meta(s, cs.neighbourhood, std::string(to_string(mode)), threads,
                                 cs.goal.cell, grid_axes(s.rank(), cs.three_d()));
  m.start = cs.start.coords;
  const auto& g = cs.grid;
  if (cs.three_d()) {
    m.cell_size = {g.cell, g.cell, g.dtheta};
    m.first_centre = {g.x0, g.y0, g.theta0};
  } else {
    m.cell_size = {g.cell, g.cell};
    m.first_centre = {g.x0, g.y0};
    m.fixed_theta = g.theta0;
  }
  return m;
}

robot_solver solve_robot_here() {
  robot_solver s;
  s.run = [](robot_plan& p, const execution_context& ctx, stepper_mode mode,
             run_file_writer* writer, const field_runner& runner, reserved_log* log) {
    const auto t1 = std::chrono::steady_clock::now();
    p.field = std::make_unique<sapf::sapf_field>(p.cs.field_shape, p.cs.neighbourhood);
    sapf::sapf_field& f = *p.field;
    sapf::map_cspace(f, p.cs.occupancy, p.cs.goal.cell);
    p.meta = robot_field_meta(p.cs, mode, ctx.threads());
    p.free_neurons = free_cells(p.cs.occupancy);
    run_options opt;
    opt.mode = mode;
    p.result =
        run_field(f, ctx, opt, runner, p.free_neurons, writer, p.name, p.meta, p.cs.occupancy, log)
            .result;
    p.field_seconds = seconds_since(t1);
    return f.activation()[static_cast<std::size_t>(p.cs.start.cell)];
  };
  s.descend = [](robot_plan& p) {
    return planning::descend(p.cs.field_shape, p.field->activation(), p.cs.start.cell,
                             p.cs.neighbourhood);
  };
  return s;
}

void check_plan_memory(const planning::problem& pr, const memory_limit& max_memory) {
  // The C-space's cells, the field over them, and the rasteriser's two layers of
  // scratch (the centre test's, the protective layer's shifted copies).
  const auto& st = pr.settings;
  const auto& ws = pr.workspace;
  const double cells = std::round((ws.xmax - ws.xmin) / st.resolution) *
                       std::round((ws.ymax - ws.ymin) / st.resolution) * st.orientations;
  const int rank = st.orientations > 1 ? 3 : 2;
  check_memory(pr.source, cells,
               field_bytes_per_cell(neighbourhood_slots(rank, st.neighbourhood)) + 4, max_memory);
}

robot_plan plan_robot(const planning::problem& pr, std::size_t r, const execution_context& ctx,
                      stepper_mode mode, run_file_writer* writer, const field_runner& runner,
                      reserved_log* log, const robot_solver& solver) {
  robot_plan p;
  p.name = "robot_" + std::to_string(r + 1);
  const auto t0 = std::chrono::steady_clock::now();
  spdlog::info("plan: {}: building the C-space", p.name);
  stop_point("plan_cspace");
  p.cs = planning::build_cspace(pr, r);
  p.cspace_seconds = seconds_since(t0);
  spdlog::info("plan: {}: C-space {} cells in {:.3f} s; simulating the field", p.name,
               p.cs.occupancy.size(), p.cspace_seconds);
  stop_point("plan_field");

  const std::int32_t at_start = solver.run(p, ctx, mode, writer, runner, log);
  if (p.result.status == run_status::cancelled) {
    p.status = {plan_status::cancelled, "the field's run was cancelled"};
    return p;
  }

  if (!p.cs.start_free)
    p.status = {plan_status::start_in_collision,
                "the start is in collision (inside a C-obstacle or its protective layer)"};
  else if (!p.cs.goal_free)
    p.status = {plan_status::goal_in_collision,
                "the goal is in collision (inside a C-obstacle or its protective layer)"};
  else if (at_start <= 0)
    p.status = {plan_status::not_connected,
                "the wave from the goal never reached the start: they are not connected in the "
                "free C-space"};
  if (!p.status) return p;
  spdlog::info("plan: {}: field done, {} wavefronts; descending", p.name, p.result.wavefronts);
  stop_point("plan_descent");
  p.cells = solver.descend(p);
  p.rows = planning::to_world(p.cs, p.cells);
  if (writer)
    write_path(*writer, p.name, "holonomic", p.rows,
               {{"motion", std::string(planning::holonomic_motion)}});
  if (pr.settings.kinematics == "carlike") {
    spdlog::info("plan: {}: converting to a car-like path", p.name);
    p.car = plan_carlike(writer, pr, p, r);
  }
  return p;
}

} // namespace wenn::tools
