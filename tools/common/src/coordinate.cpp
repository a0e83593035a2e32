#include "wenn/tools/coordinate.hpp"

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

double wrapped(double theta) {
  const double two_pi = 2 * std::numbers::pi;
  double t = std::fmod(theta, two_pi);
  if (t < 0) t += two_pi;
  return t >= two_pi ? 0.0 : t;
}

kinematics::pose pose_of(const scenario::pose& p) {
  return {Eigen::Vector2d(p.x, p.y), p.theta_degrees * std::numbers::pi / 180.0};
}

constexpr const char* coordination_motion =
    "each robot along its own path (the motion of its holonomic or carlike path), from its "
    "sample at one step to its sample at the next at a uniform rate; all robots at once";

// The memory guard of a coordination space of k robots and `cells` cells (the whole
// space, or what one path's samples alone make of it): its neurons with every neighbour
// of the field's neighbourhood, the diagram and the schedule's two bytes of
// reachability a cell; the refusal names the setting that sizes it.
void check_coordination_space(const std::string& what, double cells, int k,
                              const std::string& max_memory, const char* option) {
  try {
    check_memory(what, cells,
                 field_bytes_per_cell(neighbourhood_slots(k, coordination::field_order(k))) + 3,
                 max_memory, option);
  } catch (const input_error& e) {
    throw input_error(std::string(e.what()) +
                      "; a larger coordination_spacing gives fewer samples a path");
  }
}

} // namespace

bool coordinated(const scenario::scenario& sc) {
  return sc.robots.size() > 1 && sc.settings.coordination != "off";
}

double coordination_spacing(const scenario::scenario& sc) {
  if (sc.settings.coordination_spacing > 0) return sc.settings.coordination_spacing;
  std::vector<geometry::polygon> robots;
  for (const auto& r : sc.robots) {
    geometry::polygon p;
    for (const auto& v : r.vertices) p.emplace_back(v.x, v.y);
    robots.push_back(std::move(p));
  }
  return coordination::default_spacing(robots);
}

coordination::robot_path coordination_path(const scenario::scenario& sc, std::size_t r,
                                           const robot_plan& p, double spacing,
                                           const std::string& max_memory, const char* option) {
  const bool car = p.car && p.car->path.found;
  const double samples =
      car ? coordination::robot_path::count_curves(p.car->path.pieces, p.cs.robot, spacing)
          : coordination::robot_path::count_rows(p.rows, p.cs.robot, spacing);
  const int k = static_cast<int>(sc.robots.size());
  char what[200];
  std::snprintf(what, sizeof what,
                ": the coordination space of %d robots (%s's path alone has %.4g samples at "
                "coordination_spacing %.4g)",
                k, p.name.c_str(), samples, spacing);
  check_coordination_space(sc.source + what, samples, k, max_memory, option);
  if (car)
    return coordination::robot_path::from_curves(p.car->path.pieces, pose_of(sc.goals[r]),
                                                 p.cs.robot, spacing);
  return coordination::robot_path::from_rows(p.rows, p.cs.robot, spacing);
}

coordination_plan coordinate(const scenario::scenario& sc,
                             std::vector<coordination::robot_path> paths, stepper_mode mode,
                             const execution_context& ctx, run_file_writer* writer,
                             const field_runner& runner, reserved_log* log,
                             const std::string& max_memory, const char* option) {
  coordination_plan c;
  c.paths = std::move(paths);
  const int k = static_cast<int>(c.paths.size());
  c.test = sc.settings.coordination == "polygons" ? coordination::collision_test::polygons
                                                  : coordination::collision_test::circles;
  c.spacing = coordination_spacing(sc);
  for (const auto& p : c.paths) c.dims += (c.dims.empty() ? "" : " x ") + std::to_string(p.size());
  // The dense k-dimensional field, refused before anything is allocated when it would
  // not fit: its neurons with every neighbour of the full neighbourhood, the diagram and
  // the schedule's two bytes of reachability a cell.
  c.cells = coordination::diagram_cells(c.paths);
  check_coordination_space(sc.source + ": the coordination space of " + std::to_string(k) +
                               " robots (" + c.dims + ")",
                           c.cells, k, max_memory, option);

  spdlog::info("plan: coordination: building the diagram of {} robots ({})", k, c.dims);
  const auto t0 = clock::now();
  const coordination::diagram d = coordination::build_diagram(
      c.paths, c.test, sc.settings.coordination_moves == "single" ? 1 : 0);
  c.build_seconds = seconds_since(t0);
  c.order = d.order;
  const index_t goal = d.grid.size() - 1;

  for (int a = 0; a < k; ++a) {
    // Two appends, not "," + name: GCC 12's false -Wrestrict (bug 105329).
    if (a) c.axes += ',';
    c.axes += coordination::robot_name(a);
  }
  c.meta =
      make_field_meta(d.grid, d.order, std::string(to_string(mode)), ctx.threads(), goal, c.axes);
  c.meta.start = std::vector<std::int64_t>(static_cast<std::size_t>(k), 0);
  c.meta.first_centre.assign(static_cast<std::size_t>(k), 0.0); // an axis counts samples

  spdlog::info("plan: coordination: simulating the field");
  stop_point("coordination_field");
  const auto t1 = clock::now();
  c.field = std::make_unique<sapf::sapf_field>(d.grid, d.order); // d.order robots at once
  sapf::sapf_field& f = *c.field;
  sapf::map_cspace(f, d.occupancy, goal);
  c.free_neurons = free_cells(d.occupancy);
  run_options opt;
  opt.mode = mode;
  c.result = run_field(f, ctx, opt, runner, c.free_neurons, writer, "coordination", c.meta,
                       d.occupancy, log)
                 .result;
  if (c.result.status == run_status::cancelled) return c;
  c.field_seconds = seconds_since(t1);
  c.schedule = coordination::schedule(d, f.activation());

  for (int a = 0; a < k; ++a) {
    const auto& p = c.paths[static_cast<std::size_t>(a)];
    std::vector<double>& rows = c.path_rows.emplace_back();
    for (index_t i = 0; i < p.size(); ++i) {
      const auto& q = p.sample(i);
      rows.insert(rows.end(), {q.position.x(), q.position.y(), wrapped(q.theta)});
    }
    if (writer)
      writer->write_path(coordination::robot_name(a), "coordination", rows,
                         {{"motion", "along the robot's path, the samples of the coordination "
                                     "space's axis for this robot"},
                          {"reference_step", std::to_string(p.reference_step())},
                          {"point_step", std::to_string(p.point_step())}});
  }
  if (c.schedule.status != coordination::outcome::found) return c;

  const index_t T = c.schedule.length();
  for (index_t t = 0; t < T; ++t)
    for (int a = 0; a < k; ++a) {
      const index_t i = c.schedule.steps[static_cast<std::size_t>(t * k + a)];
      const auto& q = c.paths[static_cast<std::size_t>(a)].sample(i);
      c.poses.insert(c.poses.end(), {q.position.x(), q.position.y(), wrapped(q.theta)});
      c.samples.push_back(static_cast<double>(i));
    }
  if (writer) {
    const auto T64 = static_cast<std::uint64_t>(T), k64 = static_cast<std::uint64_t>(k);
    writer->write_array("schedule", c.poses, {T64, k64, 3},
                        {{"robots", c.axes}, {"motion", coordination_motion}},
                        {{"spacing", c.spacing}});
    writer->write_array("schedule_samples", c.samples, {T64, k64}, {{"robots", c.axes}});
  }
  return c;
}

} // namespace wenn::tools
