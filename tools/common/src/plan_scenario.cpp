#include "wenn/tools/plan_scenario.hpp"

#include <optional>

namespace wenn::tools {
namespace {

// Polygons one after the other as V x 2 vertex rows, with each one's end (its last
// vertex + 1) and its name in `kinds`, so a reader splits them without parsing text.
struct polygon_rows {
  std::vector<double> xy, ends;
};

polygon_rows rows_of(const std::vector<geometry::polygon>& polygons) {
  polygon_rows r;
  for (const auto& p : polygons) {
    for (const auto& v : p) r.xy.insert(r.xy.end(), {v.x(), v.y()});
    r.ends.push_back(static_cast<double>(r.xy.size() / 2));
  }
  return r;
}

void write_polygons(run_file_writer& w, const std::string& name,
                    const std::vector<geometry::polygon>& polygons, const std::string& kinds) {
  if (polygons.empty()) return; // HDF5 has no use for empty arrays here; absent means none
  const polygon_rows r = rows_of(polygons);
  w.write_array("problem_" + name, r.xy, {r.xy.size() / 2, 2}, {{"kinds", kinds}});
  w.write_array("problem_" + name + "_ends", r.ends, {r.ends.size()});
}

} // namespace

void write_problem(run_file_writer& w, const planning::problem& pr) {
  const auto& ws = pr.workspace;
  // The settings the file sets, as numbers where they are numbers: a reader shows what
  // the scenario asked for, and nothing it left at its default.
  std::vector<std::pair<std::string, std::string>> texts;
  std::vector<std::pair<std::string, double>> numbers;
  const auto& st = pr.settings;
  const std::pair<const char*, double> numeric[] = {
      {"resolution", st.resolution},
      {"orientations", st.orientations},
      {"neighbourhood", st.neighbourhood},
      {"protective_layer", st.protective_layer},
      {"turning_radius", st.turning_radius},
      {"shortcut_iterations", st.shortcut_iterations},
      {"reverse_cost", st.reverse_cost},
      {"reversal_cost", st.reversal_cost},
      {"seed", static_cast<double>(st.seed)},
      {"coordination_spacing", st.coordination_spacing},
      {"coordination_cells", st.coordination_cells}};
  for (const auto& [key, value] : numeric)
    if (st.lines.contains(key)) numbers.emplace_back(key, value);
  const std::pair<const char*, const std::string*> textual[] = {
      {"kinematics", &st.kinematics},
      {"coordination_moves", &st.coordination_moves},
      {"coordination", &st.coordination},
      {"coordination_axes", &st.coordination_axes},
      {"coordination_back_up", &st.coordination_back_up}};
  for (const auto& [key, value] : textual)
    if (st.lines.contains(key)) texts.emplace_back(key, *value);
  w.write_array("problem_workspace", std::vector<double>{ws.xmin, ws.xmax, ws.ymin, ws.ymax}, {4},
                std::move(texts), std::move(numbers));

  std::string kinds;
  for (std::size_t o = 0; o < ws.obstacles.size(); ++o) {
    if (o) kinds += ',';
    kinds += pr.obstacle_kinds.empty() ? "Polygon" : pr.obstacle_kinds[o];
  }
  write_polygons(w, "obstacles", ws.obstacles, kinds);
  std::vector<geometry::polygon> shapes;
  std::vector<double> starts, goals;
  kinds.clear();
  for (std::size_t r = 0; r < pr.robots.size(); ++r) {
    const auto& rb = pr.robots[r];
    shapes.push_back(rb.shape);
    starts.insert(starts.end(), {rb.start.position.x(), rb.start.position.y(), rb.start.theta});
    goals.insert(goals.end(), {rb.goal.position.x(), rb.goal.position.y(), rb.goal.theta});
    if (r) kinds += ',';
    kinds += rb.kind.empty() ? "Polygon" : rb.kind;
  }
  write_polygons(w, "robots", shapes, kinds);
  w.write_array("problem_starts", starts, {pr.robots.size(), 3});
  w.write_array("problem_goals", goals, {pr.robots.size(), 3});
}

scenario_plan plan_scenario(const planning::problem& pr, const plan_options& options,
                            plan_observer& observer) {
  check_plan_memory(pr, options.max_memory);
  // Declared before the writer: its thread reads the logs' wavefronts in place until it
  // is gone, also when a robot's planning throws after its run.
  scenario_plan out;
  const execution_context ctx(options.threads);
  std::optional<run_file_writer> writer;
  if (!options.out.empty()) {
    writer.emplace(options.out, options.command_line, options.file_options);
    writer->write_scenario(pr.text);
    write_problem(*writer, pr);
  }
  run_file_writer* w = writer ? &*writer : nullptr;
  const field_runner runner = observer.runner();
  const robot_solver solver = observer.robot_field_solver();

  // Several robots are coordinated (section 4.6.3) along the paths planned here alone;
  // each path's samples pass the coordination's memory guard as soon as it is planned.
  const bool several = coordinated(pr);
  const double spacing = several ? coordination_spacing(pr) : 0;
  std::vector<coordination::robot_path> paths;
  for (std::size_t r = 0; r < pr.robots.size(); ++r) {
    auto robot = std::make_shared<planned_robot>();
    out.robots.push_back(robot);
    robot->plan = plan_robot(pr, r, ctx, options.mode, w, runner,
                             options.keep_logs ? &robot->log : nullptr, solver);
    if (robot->plan.result.status == run_status::cancelled || observer.interrupted()) {
      out.cancelled = true;
      return out;
    }
    observer.robot_planned(robot->plan);
    if (!robot->has_path())
      ++out.failures;
    else if (several)
      paths.push_back(coordination_path(pr, r, robot->plan, spacing, options.max_memory));
  }
  if (several && out.failures == 0) {
    out.coordination = std::make_shared<coordination_plan>(
        coordinate(pr, std::move(paths), options.mode, ctx, w, runner, options.keep_logs,
                   options.max_memory, observer.coordination_solver()));
    if (out.coordination->cancelled) {
      out.cancelled = true;
      return out;
    }
    observer.coordinated(*out.coordination);
  } else if (several) {
    observer.no_coordination();
  }
  // A stop after the last field (in a descent, a conversion or the schedule) still
  // leaves no file.
  if (observer.interrupted()) {
    out.cancelled = true;
    return out;
  }
  if (writer) writer->commit();
  return out;
}

} // namespace wenn::tools
