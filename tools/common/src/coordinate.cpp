#include "wenn/tools/coordinate.hpp"
#include "wenn/tools/paths.hpp"

#include "wenn/engine/stop_point.hpp"
#include "wenn/tools/memory.hpp"

#include "wenn/sapf/setup.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace wenn::tools {
namespace {

using clock = std::chrono::steady_clock;

double seconds_since(clock::time_point t) {
  return std::chrono::duration<double>(clock::now() - t).count();
}

constexpr const char* coordination_motion =
    "each robot along its own path (the motion of its holonomic or carlike path), from its "
    "sample at one step to its sample at the next at a uniform rate; all robots at once; "
    "robots of different groups never meet";

// A count of cells as a whole number while a double holds it exactly.
std::string cells_text(double cells) {
  char b[32];
  std::snprintf(b, sizeof b, cells < 1e15 ? "%.0f" : "%.4g", cells);
  return b;
}

} // namespace

void check_coordination_space(const std::string& what, double cells, int k,
                              const memory_limit& max_memory) {
  try {
    check_memory(what, cells,
                 field_bytes_per_cell(neighbourhood_slots(k, coordination::field_order(k))) + 3,
                 max_memory);
  } catch (const input_error& e) {
    throw input_error(std::string(e.what()) +
                      "; a larger coordination_spacing gives fewer samples a path");
  }
}

bool coordinated(const planning::problem& pr) {
  return pr.robots.size() > 1 && pr.settings.coordination != "off";
}

double coordination_spacing(const planning::problem& pr) {
  if (pr.settings.coordination_spacing > 0) return pr.settings.coordination_spacing;
  std::vector<geometry::polygon> robots;
  for (const auto& r : pr.robots) robots.push_back(r.shape);
  return coordination::default_spacing(robots);
}

coordination::robot_path coordination_path(const planning::problem& pr, std::size_t r,
                                           const robot_plan& p, double spacing,
                                           const memory_limit& max_memory) {
  const bool car = p.car && p.car->path.found;
  const double samples =
      car ? coordination::robot_path::count_curves(p.car->path.pieces, p.cs.robot, spacing)
          : coordination::robot_path::count_rows(p.rows, p.cs.robot, spacing);
  const int k = static_cast<int>(pr.robots.size());
  char what[200];
  std::snprintf(what, sizeof what,
                ": the coordination space of %d robots (%s's path alone has %.4g samples at "
                "coordination_spacing %.4g)",
                k, p.name.c_str(), samples, spacing);
  check_coordination_space(pr.source + what, samples, k, max_memory);
  if (car)
    return coordination::robot_path::from_curves(p.car->path.pieces, pr.robots[r].goal, p.cs.robot,
                                                 spacing);
  return coordination::robot_path::from_rows(p.rows, p.cs.robot, spacing);
}

coordination::schedule_result solve_group(coordination_group& G, coordination::diagram& d,
                                          const group_field_options& o) {
  const auto t0 = clock::now();
  d.occupancy = coordination::diagram_rows(d, 0, d.grid.dim(0));
  G.build_seconds += seconds_since(t0);
  spdlog::info("plan: coordination: simulating the field of {}", G.axes);
  stop_point("coordination_field");
  const auto t1 = clock::now();
  const index_t goal = d.grid.size() - 1;
  G.field = std::make_unique<sapf::sapf_field>(d.grid, d.order); // d.order robots at once
  sapf::sapf_field& f = *G.field;
  sapf::map_cspace(f, d.occupancy, goal);
  G.free_neurons = free_cells(d.occupancy);
  run_options opt;
  opt.mode = o.mode;
  G.result = run_field(f, *o.ctx, opt, *o.runner, G.free_neurons, o.writer, G.field_name, G.meta,
                       d.occupancy, o.keep_logs ? &G.log : nullptr)
                 .result;
  if (G.result.status == run_status::cancelled) return {};
  G.field_seconds = seconds_since(t1);
  return coordination::schedule(d, f.activation(), o.back_up);
}

coordination_plan coordinate(const planning::problem& pr,
                             std::vector<coordination::robot_path> paths, stepper_mode mode,
                             const execution_context& ctx, run_file_writer* writer,
                             const field_runner& runner, bool keep_logs,
                             const memory_limit& max_memory, const group_solver& solver) {
  coordination_plan c;
  c.paths = std::move(paths);
  const int k = static_cast<int>(c.paths.size());
  auto u = [](auto i) { return static_cast<std::size_t>(i); };
  c.test = pr.settings.coordination == "polygons" ? coordination::collision_test::polygons
                                                  : coordination::collision_test::circles;
  c.spacing = coordination_spacing(pr);
  for (const auto& p : c.paths)
    c.samples += (c.samples.empty() ? "" : " x ") + std::to_string(p.size());
  for (int a = 0; a < k; ++a) {
    if (a) c.axes += ',';
    c.axes += coordination::robot_name(a);
  }
  const bool single = pr.settings.coordination_moves == "single";
  // One robot at a time takes the fine axes: a robot there moves only in its own steps,
  // so it could not glide through a long cell while the others stand.
  const auto kind = single || pr.settings.coordination_axes == "fine"
                        ? coordination::axes_kind::fine
                        : coordination::axes_kind::conflicts;
  c.fine_axes = kind == coordination::axes_kind::fine;

  spdlog::info("plan: coordination: which of {} robots can meet", k);
  const auto t0 = clock::now();
  const auto groups = coordination::coupled_groups(c.paths);
  c.groups_seconds = seconds_since(t0);
  int fields = 0;
  for (const auto& g : groups) fields += g.size() > 1;
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    coordination_group& G = c.groups.emplace_back();
    G.robots = groups[gi];
    for (const int r : G.robots) {
      if (!G.axes.empty()) G.axes += ',';
      G.axes += coordination::robot_name(r);
    }
    if (gi) c.groups_text += ';';
    c.groups_text += G.axes;
  }

  std::vector<coordination::schedule_result> schedules;
  int field_number = 0;
  for (auto& G : c.groups) {
    const int gk = static_cast<int>(G.robots.size());
    if (gk == 1) {
      schedules.emplace_back(); // drives straight on (side_by_side)
      G.cells = G.fine_cells = static_cast<double>(c.paths[u(G.robots[0])].size());
      continue;
    }
    G.field_name = fields == 1 ? "coordination" : "coordination_" + std::to_string(++field_number);
    std::vector<coordination::robot_path> gp;
    for (const int r : G.robots) gp.push_back(c.paths[u(r)]);
    const std::string space = pr.source + ": the coordination space of " + std::to_string(gk) +
                              " robots (" + G.axes + ")";
    if (gk > 31)
      throw input_error(space + ": expected at most 31 robots that can meet one another, got " +
                        std::to_string(gk) +
                        "; robots whose paths stay apart are coordinated "
                        "apart");
    // The pair tables come first, a byte for each pair of samples (and at most as much
    // again over cells): refused before they are made when they would not fit.
    double pair_samples = 0;
    for (std::size_t x = 0; x < gp.size(); ++x)
      for (std::size_t y = x + 1; y < gp.size(); ++y)
        pair_samples += static_cast<double>(gp[x].size()) * static_cast<double>(gp[y].size());
    try {
      check_memory(space + " (its pair tables)", pair_samples, 2, max_memory);
    } catch (const input_error& e) {
      throw input_error(std::string(e.what()) +
                        "; a larger coordination_spacing gives fewer samples a path");
    }
    spdlog::info("plan: coordination: the axes of {}", G.axes);
    const auto t1 = clock::now();
    coordination::diagram_plan plan =
        coordination::plan_diagram(gp, c.test, kind, pr.settings.coordination_cells);
    G.cells = plan.cells;
    G.fine_cells = plan.fine_cells;
    G.chunk = plan.chunk;
    if (kind == coordination::axes_kind::conflicts && plan.cells > pr.settings.coordination_cells)
      throw input_error(space + ": expected at most coordination_cells " +
                        std::to_string(static_cast<long long>(pr.settings.coordination_cells)) +
                        " cells, got " + cells_text(plan.cells) +
                        " with one cell for each stretch where a robot can meet another; a "
                        "larger coordination_cells or coordination_spacing makes fewer");
    for (const auto& ax : plan.axes)
      G.dims += (G.dims.empty() ? "" : " x ") + std::to_string(ax.cells());
    // The dense field of the group (what this process holds of it), refused before
    // anything is allocated when it would not fit.
    const std::string guarded =
        space + (kind == coordination::axes_kind::fine ? " (" + c.samples + ")"
                                                       : " (" + G.dims + " cells)");
    solver.guard(guarded, plan.cells, gk, max_memory);

    spdlog::info("plan: coordination: the diagram of {} ({} cells)", G.axes, G.dims);
    coordination::diagram d = coordination::diagram_frame(std::move(plan), single ? 1 : 0);
    d.names = G.robots;
    G.order = d.order;
    G.axis_cells = d.axes;
    const index_t goal = d.grid.size() - 1;
    G.meta =
        make_field_meta(d.grid, d.order, std::string(to_string(mode)), ctx.threads(), goal, G.axes);
    G.meta.start = std::vector<std::int64_t>(u(gk), 0);
    G.meta.first_centre.assign(u(gk), 0.0); // an axis counts cells
    group_field_options o;
    o.mode = mode;
    o.ctx = &ctx;
    o.writer = writer;
    o.runner = &runner;
    o.keep_logs = keep_logs;
    o.back_up = pr.settings.coordination_back_up == "on";
    o.max_memory = max_memory;
    o.space = guarded;
    G.build_seconds = seconds_since(t1);
    const coordination::schedule_result over_cells = solver.solve(G, d, o);
    if (G.result.status == run_status::cancelled) {
      c.cancelled = true;
      c.status = {plan_status::cancelled, "the coordination field's run was cancelled"};
      return c;
    }
    G.schedule = coordination::to_samples(d, over_cells);
    schedules.push_back(G.schedule);
    if (writer)
      for (std::size_t j = 0; j < G.robots.size(); ++j) {
        const auto& ax = G.axis_cells[j];
        std::vector<double> rows;
        for (index_t cell = 0; cell < ax.cells(); ++cell)
          rows.insert(rows.end(), {static_cast<double>(ax.first[u(cell)]),
                                   static_cast<double>(ax.last_sample(cell))});
        write_path(*writer, coordination::robot_name(G.robots[j]), "coordination_cells", rows,
                   {{"field", G.field_name},
                    {"columns", "first and last sample of each cell of the field's axis "
                                "for this robot"}},
                   2);
      }
  }

  for (int a = 0; a < k; ++a) {
    const auto& p = c.paths[u(a)];
    std::vector<double>& rows = c.path_rows.emplace_back();
    for (index_t i = 0; i < p.size(); ++i) {
      const auto& q = p.sample(i);
      rows.insert(rows.end(), {q.position.x(), q.position.y(), kinematics::wrap_2pi(q.theta)});
    }
    if (writer)
      write_path(*writer, coordination::robot_name(a), "coordination", rows,
                 {{"motion", "along the robot's path, the samples its schedule "
                             "steps through"},
                  {"reference_step", std::to_string(p.reference_step())},
                  {"point_step", std::to_string(p.point_step())}});
  }
  // The first group that failed speaks for the scenario.
  for (const auto& s : schedules)
    if (s.status != coordination::outcome::found) {
      c.schedule = s;
      c.status = plan_status::of(s);
      return c;
    }
  std::vector<index_t> sizes;
  for (const auto& p : c.paths) sizes.push_back(p.size());
  c.schedule = coordination::side_by_side(groups, schedules, sizes);
  c.status = plan_status::of(c.schedule);

  const index_t T = c.schedule.length();
  for (index_t t = 0; t < T; ++t)
    for (int a = 0; a < k; ++a) {
      const index_t i = c.schedule.steps[u(t * k + a)];
      const auto& q = c.paths[u(a)].sample(i);
      c.poses.insert(c.poses.end(),
                     {q.position.x(), q.position.y(), kinematics::wrap_2pi(q.theta)});
      c.samples_rows.push_back(static_cast<double>(i));
    }
  if (writer) {
    const auto T64 = static_cast<std::uint64_t>(T), k64 = static_cast<std::uint64_t>(k);
    writer->write_array(
        "schedule", c.poses, {T64, k64, 3},
        {{"robots", c.axes}, {"groups", c.groups_text}, {"motion", coordination_motion}},
        {{"spacing", c.spacing}});
    writer->write_array("schedule_samples", c.samples_rows, {T64, k64}, {{"robots", c.axes}});
  }
  return c;
}

} // namespace wenn::tools
