// wenn.plan: every robot of a scenario planned through tools::plan_scenario, the loop
// `wenn plan` runs, and the results as Plan, Robot and Coordination.
#include "common.hpp"

#include "wenn/scenario/scenario.hpp"
#include "wenn/tools/outputs.hpp"
#include "wenn/tools/plan_scenario.hpp"

namespace wenn::python {
namespace {

struct robot {
  std::string name;
  std::shared_ptr<run_state> field;
  py::object path = py::none();
  py::object carlike = py::none();
  std::optional<std::string> why, carlike_why;
  std::vector<index_t> start, goal;
};

// The coordination of several robots: what `wenn plan` prints and writes of it.
struct coordination_result {
  std::string outcome;
  std::shared_ptr<run_state> field;               // the one group's, when only one has a field
  std::vector<std::shared_ptr<run_state>> fields; // one per group of two or more robots
  std::vector<std::vector<std::string>> groups;
  std::vector<py::object> cells; // per robot, c x 2 first and last samples, or None
  std::vector<py::object> paths; // per robot, n_a x 3 samples
  py::object schedule = py::none(), samples = py::none();
  std::optional<index_t> makespan;
  std::optional<std::string> why;
  std::vector<std::string> robots; // a failure's
  double spacing = 0;
};

struct plan_result {
  std::string scenario;
  std::vector<robot> robots;
  std::optional<coordination_result> coordination;
};

// Python's side of the planning loop: fields run with the GIL released, Ctrl-C seen
// between cycles (python_runner); nothing printed, the results returned.
class plan_collector : public tools::plan_observer {
public:
  tools::field_runner runner() override { return runner_.runner(); }
  void rethrow() { runner_.rethrow(); }

private:
  python_runner runner_{py::none{}};
};

plan_result plan(py::object scenario_arg, std::optional<std::filesystem::path> out,
                 const std::string& mode, std::optional<int> threads, const std::string& compress,
                 py::object max_memory_arg) {
  planning::problem pr;
  // Text has lines; a path has none.
  if (py::isinstance<py::str>(scenario_arg) &&
      scenario_arg.cast<std::string>().find('\n') != std::string::npos) {
    pr = scenario::load(scenario::parse(scenario_arg.cast<std::string>(), "scenario"));
  } else {
    const auto path = scenario_arg.cast<std::filesystem::path>();
    if (out) tools::refuse_writing_over({"out", out->string()}, {{"scenario", path.string()}});
    pr = scenario::read_problem(path);
  }
  tools::plan_options opt;
  opt.mode = mode_of(mode);
  opt.threads = threads_of(threads);
  opt.file_options = file_options_of(compress);
  opt.max_memory = max_memory_of(max_memory_arg);
  opt.keep_logs = true;
  if (out) {
    opt.out = *out;
    opt.command_line = python_command_line("plan");
  }
  plan_collector collector;
  tools::scenario_plan planned;
  {
    py::gil_scoped_release nogil;
    planned = tools::plan_scenario(pr, opt, collector);
  }
  collector.rethrow();

  plan_result res;
  res.scenario = pr.text;
  for (const auto& o : planned.robots) {
    auto& p = o->plan;
    robot rb;
    rb.name = p.name;
    rb.field = run_state_of(o, *p.field, o->log, p.meta, p.result, p.name);
    rb.field->field_seconds = p.field_seconds;
    rb.start = p.cs.start.coords;
    rb.goal = p.cs.goal.coords;
    if (!p.status) {
      rb.why = p.status.why();
    } else {
      rb.path = rows_array(p.rows, 3);
      if (p.car && p.car->status)
        rb.carlike = rows_array(p.car->samples, 4);
      else if (p.car)
        rb.carlike_why = p.car->status.why();
    }
    res.robots.push_back(std::move(rb));
  }
  if (const auto& co = planned.coordination) {
    const auto& c = *co;
    coordination_result cr;
    cr.outcome = c.status.as_string();
    cr.cells.assign(c.paths.size(), py::none());
    for (auto& g : co->groups) {
      std::vector<std::string> names;
      for (const int r : g.robots) names.push_back(coordination::robot_name(r));
      cr.groups.push_back(std::move(names));
      if (!g.field) continue;
      auto st = run_state_of(co, *g.field, g.log, g.meta, g.result, g.field_name);
      st->field_seconds = g.field_seconds;
      cr.fields.push_back(std::move(st));
      for (std::size_t j = 0; j < g.robots.size(); ++j) {
        std::vector<index_t> rows;
        const auto& ax = g.axis_cells[j];
        for (index_t cell = 0; cell < ax.cells(); ++cell)
          rows.insert(rows.end(), {ax.first[static_cast<std::size_t>(cell)], ax.last_sample(cell)});
        cr.cells[static_cast<std::size_t>(g.robots[j])] = py::array_t<index_t>(
            std::vector<py::ssize_t>{static_cast<py::ssize_t>(ax.cells()), 2}, rows.data());
      }
    }
    if (cr.fields.size() == 1) cr.field = cr.fields.front();
    for (const auto& rows : c.path_rows) cr.paths.push_back(rows_array(rows, 3));
    cr.spacing = c.spacing;
    const auto k = static_cast<py::ssize_t>(c.paths.size());
    if (c.status) {
      const py::ssize_t T = c.schedule.length();
      cr.schedule = py::array_t<double>(std::vector<py::ssize_t>{T, k, 3}, c.poses.data());
      cr.samples = py::array_t<index_t>(std::vector<py::ssize_t>{T, k}, c.schedule.steps.data());
      cr.makespan = T - 1;
    } else {
      cr.why = c.status.why();
      for (const int r : c.status.robots()) cr.robots.push_back(coordination::robot_name(r));
    }
    res.coordination = std::move(cr);
  }
  return res;
}

} // namespace

void register_plan(py::module_& m) {
  py::class_<robot>(m, "Robot", "One robot of a plan.")
      .def_readonly("name", &robot::name, "'robot_1', ...: its field's name in the run file.")
      .def_readonly("field", &robot::field, "The robot's C-space field at equilibrium (a Run).")
      .def_readonly("path", &robot::path,
                    "The holonomic path: K x 3 rows of x, y, theta (world units, radians); None "
                    "when there is none (see why).")
      .def_readonly("carlike", &robot::carlike,
                    "For a car-like robot, K x 4 rows of x, y, theta, direction of travel; else "
                    "None (see carlike_why).")
      .def_readonly("why", &robot::why, "Why there is no holonomic path, or None.")
      .def_readonly("carlike_why", &robot::carlike_why,
                    "Why there is no car-like path for a car-like robot, or None.")
      .def_property_readonly(
          "start", [](const robot& r) { return py::tuple(py::cast(r.start)); },
          "The start's cell (grid coordinates).")
      .def_property_readonly(
          "goal", [](const robot& r) { return py::tuple(py::cast(r.goal)); },
          "The goal's cell (grid coordinates).");

  py::class_<coordination_result>(m, "Coordination",
                                  R"(Several robots coordinated along their paths (section 4.6.3).

outcome 'found' gives the schedule; otherwise why and robots say what failed, as
`wenn plan` prints it (exit 3 there).)")
      .def_readonly("outcome", &coordination_result::outcome,
                    "'found', 'start_collides', 'goal_collides', 'blocked' (the paths block "
                    "each other for good) or 'must_back_up' (coordination_back_up off: only a "
                    "schedule moving a robot back "
                    "exists).")
      .def_readonly("field", &coordination_result::field,
                    "The coordination field (a Run) when one group of robots has one (the run "
                    "file's /fields/coordination): one axis per robot of the group, its cells "
                    "along its path; None when several groups have fields (see fields).")
      .def_property_readonly(
          "fields", [](const coordination_result& c) { return py::tuple(py::cast(c.fields)); },
          "One field (a Run) per group of two or more robots, in the order of groups, named "
          "as in the run file (coordination, or coordination_1, coordination_2, ...).")
      .def_property_readonly(
          "groups", [](const coordination_result& c) { return py::tuple(py::cast(c.groups)); },
          "The robots that can meet, group by group (lists of 'robot_N'); robots of different "
          "groups never meet, and a robot meeting no one is a group alone, without a field.")
      .def_readonly("cells", &coordination_result::cells,
                    "Per robot, c x 2 int64: the first and last sample of each cell of its "
                    "field's axis (/paths/robot_N/coordination_cells); None for a robot alone.")
      .def_readonly("paths", &coordination_result::paths,
                    "Per robot, its path's samples as n_a x 3 rows of x, y, theta (the run "
                    "file's /paths/robot_N/coordination).")
      .def_readonly("schedule", &coordination_result::schedule,
                    "T x R x 3 float64: every robot's pose (x, y, theta) at each step, the run "
                    "file's /schedule; None when there is none.")
      .def_readonly("samples", &coordination_result::samples,
                    "T x R int64: every robot's sample index (into paths[r]) at each step, the "
                    "run file's /schedule_samples; None when there is none.")
      .def_readonly("makespan", &coordination_result::makespan,
                    "T - 1, the steps of the schedule; None when there is none.")
      .def_readonly("why", &coordination_result::why,
                    "Why there is no schedule (the command line's message), or None.")
      .def_property_readonly(
          "robots", [](const coordination_result& c) { return py::tuple(py::cast(c.robots)); },
          "The robots a failure names ('robot_1', ...); empty when found.")
      .def_readonly("spacing", &coordination_result::spacing,
                    "World units of travel between a path's samples, at most.");

  py::class_<plan_result>(m, "Plan", "The plans of a scenario's robots.")
      .def_readonly("scenario", &plan_result::scenario, "The scenario text.")
      .def_readonly("robots", &plan_result::robots, "One Robot per robot, in order.")
      .def_readonly("coordination", &plan_result::coordination,
                    "For two or more robots that all have a path (and coordination not off): "
                    "their Coordination; else None.");

  m.def("plan", &plan, py::arg("scenario"), py::kw_only(), py::arg("out") = py::none(),
        py::arg("mode") = "event", py::arg("threads") = py::none(), py::arg("compress") = "none",
        py::arg("max_memory") = py::none(),
        R"(Plan every robot of a scenario (docs/SCENARIO_FORMAT.md), as `wenn plan` does.

scenario: a path, or the scenario's text (a str with line breaks).
out: also write the run file, as `wenn plan --out` does.
compress: the run file's wavefront log, 'none' or 'lz4' (`wenn plan --compress`).
max_memory: refuse (ValueError) a C-space or coordination space that would need more,
    as `wenn plan --max-memory` does: bytes as an int, or a str such as '8G'.
A robot without a path is no error: its why says what stopped it. Two or more robots
are then coordinated along their paths: the result's coordination holds the schedule,
or why there is none.)");

  // For the tests: the translation above is reached only by errors that should not
  // happen, so this throws each kind on demand through the same path.
}

} // namespace wenn::python
