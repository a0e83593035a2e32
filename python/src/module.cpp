// The Python module `wenn` (docs/PYTHON.md): the simulator, the run file and the
// planner from Python and numpy. What it shares with the command line lives in
// tools/common (wenn_tools); this file converts arguments, releases the GIL around the
// engine, hands Ctrl-C and on_cycle through between cycles, and shows the engine's
// arrays to numpy without copying them.
#include "wenn/engine/errors.hpp"
#include "wenn/engine/stop_point.hpp"
#include "wenn/runfile/replay.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/scenario/scenario.hpp"
#include "wenn/tools/coordinate.hpp"
#include "wenn/tools/logging.hpp"
#include "wenn/tools/outputs.hpp"
#include "wenn/tools/paths.hpp"
#include "wenn/tools/plan.hpp"
#include "wenn/tools/replay.hpp"
#include "wenn/tools/simulate.hpp"
#include "wenn/tools/verify.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <optional>
#include <string>
#include <vector>

namespace py = pybind11;
using wenn::index_t;

namespace {

// ---------------------------------------------------------------------------------------
// Arguments

[[noreturn]] void bad(const std::string& msg) {
  throw wenn::input_error(msg);
}

// A tuple of integers (Python ints or numpy integers, not floats), named `what` in errors.
std::vector<std::int64_t> index_tuple(py::handle obj, const char* what) {
  std::vector<std::int64_t> out;
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj))
    bad(std::string(what) + ": expected a tuple of integers, got " +
        std::string(py::str(py::type::of(obj).attr("__name__"))));
  for (const py::handle item : py::reinterpret_borrow<py::sequence>(obj)) {
    PyObject* index = PyNumber_Index(item.ptr());
    if (!index) {
      PyErr_Clear();
      bad(std::string(what) + ": expected a tuple of integers, got " + std::string(py::repr(obj)));
    }
    out.push_back(py::reinterpret_steal<py::int_>(index).cast<std::int64_t>());
  }
  return out;
}

wenn::stepper_mode mode_of(const std::string& mode) {
  const auto m = wenn::parse_stepper_mode(mode);
  if (!m) bad("mode: expected sweep or event, got '" + mode + "'");
  return *m;
}

// max_memory: None (the available memory), bytes as an int, or the command line's text
// ("8G"); checked where the command line checks --max-memory, with its message.
std::string max_memory_of(py::handle max_memory) {
  if (max_memory.is_none()) return "";
  if (py::isinstance<py::str>(max_memory)) return max_memory.cast<std::string>();
  if (py::isinstance<py::int_>(max_memory) && !py::isinstance<py::bool_>(max_memory))
    return py::str(max_memory).cast<std::string>();
  bad("max_memory: expected a size in bytes (an int) or a str such as '8G', got " +
      std::string(py::str(py::type::of(max_memory).attr("__name__"))));
}

wenn::run_file_options file_options_of(const std::string& compress) {
  const auto c = wenn::parse_wavefront_compression(compress);
  if (!c) bad("compress: expected none or lz4, got '" + compress + "'");
  return {*c};
}

int threads_of(const std::optional<int>& threads) {
  if (threads && *threads < 1)
    bad("threads: expected a positive number, got " + std::to_string(*threads));
  return threads.value_or(0);
}

// The run file's command_line attribute for a file written from Python.
std::string python_command_line(const char* function) {
  std::string s = "wenn.";
  s += function;
  s += " from Python:";
  // += rather than " " + ...: GCC 12's false -Wrestrict (bug 105329).
  for (const auto& a : py::module_::import("sys").attr("argv")) {
    s += ' ';
    s += py::str(a).cast<std::string>();
  }
  return s;
}

// ---------------------------------------------------------------------------------------
// Ctrl-C and on_cycle between cycles

// The field runner the module gives the shared code: it runs with the GIL released and
// takes it back only between cycles: every cycle when there is a callback, otherwise
// after the first cycle and then at most every 20 ms, to see whether Ctrl-C was pressed
// (PyErr_CheckSignals). A Python exception stops the run (cancelled) and is raised
// again by rethrow().
class python_runner {
public:
  explicit python_runner(py::object on_cycle)
      : callback_(std::move(on_cycle)), has_callback_(!callback_.is_none()) {}

  wenn::tools::field_runner runner() {
    return [this](wenn::sapf::sapf_field& f, const wenn::execution_context& ctx,
                  wenn::run_options opt, index_t) {
      opt.on_cycle = [this](const wenn::cycle_report& r) { return between_cycles(r); };
      return wenn::run(f, ctx, opt);
    };
  }

  /// With the GIL: raises the exception that stopped the run, if one did.
  void rethrow() {
    if (error_) {
      py::error_already_set e = std::move(*error_);
      error_.reset();
      throw e;
    }
  }

private:
  bool between_cycles(const wenn::cycle_report& r) {
    wenn::stop_point("wavefront", r.wavefronts); // a test's moment (stop_point.hpp)
    if (!has_callback_) {
      const auto now = std::chrono::steady_clock::now();
      if (now - last_check_ < std::chrono::milliseconds(20)) return true;
      last_check_ = now;
    }
    py::gil_scoped_acquire gil;
    try {
      bool go_on = true;
      if (has_callback_) {
        // Cycle K has just produced wavefront K - 1.
        const py::object ret = callback_(r.wavefronts, r.wavefront_size);
        go_on = ret.is_none() || ret.cast<bool>();
      }
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      return go_on;
    } catch (py::error_already_set& e) {
      error_.emplace(std::move(e));
      return false;
    }
  }

  py::object callback_;
  bool has_callback_;
  std::chrono::steady_clock::time_point last_check_{}; // long ago: the first cycle checks
  std::optional<py::error_already_set> error_;
};

// ---------------------------------------------------------------------------------------
// States: a field's arrays, shown to numpy as views

using wenn::tools::reserved_log;

// A field at some cycle: what State (replay) and Run (simulate, plan) show. The arrays
// point into memory owned by `owner`; numpy arrays keep the State's Python object, and
// so the owner, alive.
struct state {
  virtual ~state() = default;
  std::shared_ptr<void> owner;
  std::string field;
  wenn::field_meta meta; // cycles = the wavefronts here
  std::vector<py::ssize_t> dims;
  int connectivity = 0;
  const std::int32_t* activation = nullptr;
  // The connections, as the field or the file holds them: one per neuron, 0 for none, k
  // for the connection from neighbour i_k; uint8 (conn_width 1) or uint16 (2).
  const void* conn = nullptr;
  int conn_width = 1;
  const std::uint8_t* occupancy = nullptr;
  const index_t* neurons = nullptr;
  const index_t* offsets = nullptr; // cycles + 1 values
  // Made from the connections on first use only (a whole weight vector a neuron is n
  // times the field's own weights): the dense w_i, and the slots.
  std::vector<std::uint8_t> dense;
  std::vector<std::int16_t> slots;
  bool dense_made = false, slots_made = false;

  std::uint16_t connection(std::size_t i) const {
    if (conn_width == 1) return static_cast<const std::uint8_t*>(conn)[i];
    return static_cast<const std::uint16_t*>(conn)[i];
  }

  index_t cycles() const { return meta.cycles; }
  index_t size() const {
    index_t n = 1;
    for (const auto d : dims) n *= d;
    return n;
  }
};

struct run_state : state {
  wenn::run_result result;
  double field_seconds = 0;
};

template <class T>
py::array view(py::handle owner, const T* data, std::vector<py::ssize_t> shape) {
  py::array_t<T> a(std::move(shape), data, owner);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

template <class T>
py::array view(py::handle owner, const T* data, py::ssize_t n) {
  return view(owner, data, std::vector<py::ssize_t>{n});
}

py::dict attributes_of(const wenn::field_meta& m) {
  py::dict d;
  d["dims"] = py::tuple(py::cast(m.dims));
  std::vector<bool> periodic;
  for (const auto p : m.periodic) periodic.push_back(p != 0);
  d["periodic"] = py::tuple(py::cast(periodic));
  d["neighbourhood"] = m.neighbourhood;
  d["neighbourhood_order"] = m.neighbourhood_order;
  d["mode"] = m.mode;
  d["threads"] = m.threads;
  d["goal"] = py::tuple(py::cast(m.goal));
  if (m.start) d["start"] = py::tuple(py::cast(*m.start));
  d["cycles"] = m.cycles;
  d["axes"] = m.axes;
  d["cell_size"] = py::tuple(py::cast(m.cell_size));
  d["first_centre"] = py::tuple(py::cast(m.first_centre));
  if (m.fixed_theta) d["fixed_theta"] = *m.fixed_theta;
  return d;
}

const char* status_text(wenn::run_status s) {
  switch (s) {
  case wenn::run_status::equilibrium:
    return "equilibrium";
  case wenn::run_status::cycle_budget:
    return "cycle_budget";
  case wenn::run_status::cancelled:
    return "cancelled";
  }
  return "?";
}

// Everything a run leaves (the field, its log) owned by one object.
template <class Owner>
std::shared_ptr<run_state> run_state_of(std::shared_ptr<Owner> owner, wenn::sapf::sapf_field& f,
                                        const reserved_log& log, wenn::field_meta meta,
                                        const wenn::run_result& result, std::string name) {
  auto s = std::make_shared<run_state>();
  s->field = std::move(name);
  s->meta = std::move(meta);
  s->meta.cycles = result.wavefronts;
  for (const auto d : f.grid_shape().dims()) s->dims.push_back(static_cast<py::ssize_t>(d));
  s->connectivity = f.connectivity();
  s->activation = f.activation().data();
  s->conn = f.weight_bytes().data();
  s->conn_width = f.connection_width();
  s->occupancy = f.inhibitory().data(); // map_cspace: unit inhibition exactly on obstacles
  s->neurons = log.neurons.data();
  s->offsets = log.offsets.data();
  s->result = result;
  s->owner = std::move(owner);
  return s;
}

state& self_state(py::handle self) {
  return self.cast<state&>();
}

// The shapes of State's arrays.
std::vector<py::ssize_t> field_shape(const state& s) {
  return s.dims;
}
std::vector<py::ssize_t> weights_shape(const state& s) {
  auto d = s.dims;
  d.push_back(s.connectivity);
  return d;
}
py::ssize_t offsets_size(const state& s) {
  return static_cast<py::ssize_t>(s.cycles() + 1);
}
py::ssize_t neurons_size(const state& s) {
  return static_cast<py::ssize_t>(s.offsets[s.cycles()]);
}

// The getter of a State property: the array at s.*data, of shape shape(s), as a
// read-only view that keeps the State alive.
template <class T, class Shape>
auto array_property(const T* state::*data, Shape shape) {
  return [data, shape](py::object self) {
    const state& s = self_state(self);
    return view(self, s.*data, shape(s));
  };
}

// ---------------------------------------------------------------------------------------
// wenn.simulate

std::shared_ptr<run_state> simulate(py::array occupancy, py::handle goal, const std::string& mode,
                                    std::optional<int> threads, int neighbourhood,
                                    py::object periodic, std::optional<index_t> max_cycles,
                                    std::optional<std::filesystem::path> out, py::object on_cycle,
                                    const std::string& compress, py::object max_memory) {
  const py::dtype dt = occupancy.dtype();
  if (!(dt.kind() == 'b' || (dt.kind() == 'u' && dt.itemsize() == 1)))
    bad("occupancy: expected a numpy array of bool or uint8, got dtype " +
        dt.attr("name").cast<std::string>());
  // Both dtypes are one byte a cell, non-zero where blocked: read in place when the
  // array is C-contiguous.
  py::array occ = py::module_::import("numpy").attr("ascontiguousarray")(occupancy);
  std::vector<index_t> dims;
  for (py::ssize_t a = 0; a < occ.ndim(); ++a) dims.push_back(occ.shape(a));
  std::vector<bool> wrap;
  if (!periodic.is_none())
    for (const py::handle p : py::reinterpret_borrow<py::iterable>(periodic))
      wrap.push_back(py::cast<bool>(p));

  struct owner_t {
    std::unique_ptr<wenn::tools::simulation> sim;
    reserved_log log;
  };
  auto owner = std::make_shared<owner_t>();
  wenn::tools::simulation_request rq;
  rq.grid = wenn::shape(dims, wrap);
  rq.occupancy = {static_cast<const std::uint8_t*>(occ.data()),
                  static_cast<std::size_t>(occ.size())};
  rq.goal = index_tuple(goal, "goal");
  rq.neighbourhood = neighbourhood;
  rq.mode = mode_of(mode);
  rq.threads = threads_of(threads);
  if (max_cycles && *max_cycles < 0)
    bad("max_cycles: expected a number >= 0, got " + std::to_string(*max_cycles));
  rq.max_cycles = max_cycles.value_or(-1);
  rq.file_options = file_options_of(compress);
  if (out) {
    rq.out = *out;
    rq.command_line = python_command_line("simulate");
  }
  rq.source = "occupancy";
  rq.max_memory = max_memory_of(max_memory);
  rq.max_memory_option = "max_memory";
  rq.log = &owner->log;
  python_runner pr(std::move(on_cycle));
  rq.runner = pr.runner();
  {
    py::gil_scoped_release nogil;
    owner->sim = wenn::tools::simulate(rq);
  }
  pr.rethrow();
  auto& sim = *owner->sim;
  auto s = run_state_of(owner, sim.field, owner->log, sim.meta, sim.result, "map");
  s->field_seconds = sim.field_seconds;
  return s;
}

// ---------------------------------------------------------------------------------------
// wenn.open

struct run_file {
  std::string path;
};

run_file open_run_file(const std::filesystem::path& path) {
  (void)wenn::run_file_reader(path); // the same checks as every command's
  return {path.string()};
}

std::string field_name(const run_file& rf, const std::optional<std::string>& field) {
  return wenn::tools::choose_field(rf.path, field.value_or(""), "field=");
}

std::shared_ptr<state> replay_state(const run_file& rf, std::optional<index_t> cycle,
                                    const std::optional<std::string>& field) {
  const std::string name = field_name(rf, field);
  struct owner_t {
    std::vector<std::int32_t> activation;
    std::vector<std::uint8_t> occupancy;
    std::vector<std::uint16_t> connections;
    wenn::replayed_state replayed;
  };
  auto owner = std::make_shared<owner_t>();
  auto s = std::make_shared<state>();
  {
    py::gil_scoped_release nogil;
    const wenn::field_log_reader log(rf.path, name);
    const index_t C = log.cycles();
    if (cycle) wenn::tools::check_cycle(rf.path, name, C, *cycle, "cycle");
    owner->replayed = wenn::replay(log, cycle.value_or(C));
    owner->activation = wenn::replayed_activation(log, owner->replayed);
    owner->connections = wenn::replayed_weights(log, owner->replayed);
    owner->occupancy = log.read_occupancy();
    s->meta = log.meta();
    // The file keeps each neuron's connection; SAPF's learning makes that one weight 1 and
    // the others 0 (eq. 3.10), which gives the full weight vectors back when asked.
    s->connectivity = wenn::connectivity_of(s->meta);
  }
  s->field = name;
  s->meta.cycles = owner->replayed.cycle;
  for (const auto d : s->meta.dims) s->dims.push_back(static_cast<py::ssize_t>(d));
  s->activation = owner->activation.data();
  s->conn = owner->connections.data();
  s->conn_width = 2;
  s->occupancy = owner->occupancy.data();
  s->neurons = owner->replayed.neurons.data();
  s->offsets = owner->replayed.offsets.data();
  s->owner = owner;
  return s;
}

py::handle verify_error;

py::list verify(const run_file& rf) {
  std::vector<wenn::tools::field_verdict> verdicts;
  python_runner pr(py::none{});
  {
    py::gil_scoped_release nogil;
    verdicts = wenn::tools::verify_file(rf.path, pr.runner());
  }
  pr.rethrow();
  py::list lines;
  for (const auto& v : verdicts) {
    if (v.difference) {
      PyErr_SetString(verify_error.ptr(), v.difference->c_str());
      throw py::error_already_set();
    }
    lines.append("verified: " + v.summary);
  }
  return lines;
}

// ---------------------------------------------------------------------------------------
// wenn.plan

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

const char* outcome_text(wenn::coordination::outcome o) {
  using wenn::coordination::outcome;
  switch (o) {
  case outcome::found:
    return "found";
  case outcome::start_collides:
    return "start_collides";
  case outcome::goal_collides:
    return "goal_collides";
  case outcome::blocked:
    return "blocked";
  case outcome::must_back_up:
    return "must_back_up";
  }
  return "?";
}

py::array rows_array(const std::vector<double>& rows, py::ssize_t columns) {
  return py::array_t<double>(
      std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows.size()) / columns, columns},
      rows.data());
}

plan_result plan(py::object scenario_arg, std::optional<std::filesystem::path> out,
                 const std::string& mode, std::optional<int> threads, const std::string& compress,
                 py::object max_memory_arg) {
  wenn::scenario::scenario sc;
  std::string source;
  // Text has lines; a path has none.
  if (py::isinstance<py::str>(scenario_arg) &&
      scenario_arg.cast<std::string>().find('\n') != std::string::npos) {
    source = "scenario";
    sc = wenn::scenario::parse(scenario_arg.cast<std::string>(), source);
  } else {
    const auto path = scenario_arg.cast<std::filesystem::path>();
    source = path.string();
    if (out) wenn::tools::refuse_writing_over({"out", out->string()}, {{"scenario", source}});
    sc = wenn::scenario::read(path);
  }
  const wenn::stepper_mode m = mode_of(mode);
  const int n_threads = threads_of(threads);
  const wenn::run_file_options file_options = file_options_of(compress);
  const std::string max_memory = max_memory_of(max_memory_arg);
  wenn::tools::check_plan_memory(sc, source, max_memory, "max_memory");

  struct owner_t {
    wenn::tools::robot_plan plan;
    reserved_log log;
  };
  struct coordination_owner_t {
    wenn::tools::coordination_plan plan;
  };
  std::vector<std::shared_ptr<owner_t>> owners;
  std::shared_ptr<coordination_owner_t> co;
  python_runner pr(py::none{});
  {
    const std::string command_line = out ? python_command_line("plan") : "";
    py::gil_scoped_release nogil;
    const wenn::execution_context ctx(n_threads);
    std::optional<wenn::run_file_writer> writer;
    if (out) {
      writer.emplace(*out, command_line, file_options);
      writer->write_scenario(sc.text);
    }
    for (std::size_t r = 0; r < sc.robots.size(); ++r) {
      // Kept before it is filled: the writer's thread reads the log's wavefronts in
      // place until the writer is gone, also when plan_robot throws after the run.
      auto o = std::make_shared<owner_t>();
      owners.push_back(o);
      o->plan =
          wenn::tools::plan_robot(sc, r, ctx, m, writer ? &*writer : nullptr, pr.runner(), &o->log);
      if (o->plan.result.status == wenn::run_status::cancelled) break;
    }
    bool cancelled =
        !owners.empty() && owners.back()->plan.result.status == wenn::run_status::cancelled;
    // As `wenn plan`: several robots are coordinated along their paths when every one
    // has one.
    bool all_paths = true;
    for (const auto& o : owners)
      all_paths = all_paths && o->plan.why.empty() && (!o->plan.car || o->plan.car->path.found);
    if (!cancelled && all_paths && wenn::tools::coordinated(sc)) {
      const double spacing = wenn::tools::coordination_spacing(sc);
      std::vector<wenn::coordination::robot_path> paths;
      for (std::size_t r = 0; r < owners.size(); ++r)
        paths.push_back(wenn::tools::coordination_path(sc, r, owners[r]->plan, spacing, max_memory,
                                                       "max_memory"));
      co = std::make_shared<coordination_owner_t>();
      co->plan = wenn::tools::coordinate(sc, std::move(paths), m, ctx, writer ? &*writer : nullptr,
                                         pr.runner(), true, max_memory, "max_memory");
      cancelled = co->plan.cancelled;
    }
    if (writer && !cancelled) writer->commit();
  }
  pr.rethrow();

  plan_result res;
  res.scenario = sc.text;
  for (const auto& o : owners) {
    auto& p = o->plan;
    robot rb;
    rb.name = p.name;
    rb.field = run_state_of(o, *p.field, o->log, p.meta, p.result, p.name);
    rb.field->field_seconds = p.field_seconds;
    rb.start = p.cs.start.coords;
    rb.goal = p.cs.goal.coords;
    if (!p.why.empty()) {
      rb.why = p.why;
    } else {
      rb.path = rows_array(p.rows, 3);
      if (p.car && p.car->path.found)
        rb.carlike = rows_array(p.car->samples, 4);
      else if (p.car)
        rb.carlike_why = p.car->path.why;
    }
    res.robots.push_back(std::move(rb));
  }
  if (co) {
    const auto& c = co->plan;
    coordination_result cr;
    cr.outcome = outcome_text(c.schedule.status);
    cr.cells.assign(c.paths.size(), py::none());
    for (auto& g : co->plan.groups) {
      std::vector<std::string> names;
      for (const int r : g.robots) names.push_back(wenn::coordination::robot_name(r));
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
    if (c.schedule.status == wenn::coordination::outcome::found) {
      const py::ssize_t T = c.schedule.length();
      cr.schedule = py::array_t<double>(std::vector<py::ssize_t>{T, k, 3}, c.poses.data());
      cr.samples = py::array_t<index_t>(std::vector<py::ssize_t>{T, k}, c.schedule.steps.data());
      cr.makespan = T - 1;
    } else {
      cr.why = c.schedule.why;
      for (const int r : c.schedule.robots) cr.robots.push_back(wenn::coordination::robot_name(r));
    }
    res.coordination = std::move(cr);
  }
  return res;
}

} // namespace

PYBIND11_MODULE(wenn, m) {
  m.doc() = R"(The Wave Expansion Neural Network (WENN) simulator and planner.

simulate() runs a SAPF field over a numpy occupancy array; open() reads a run file
(its fields, a replay at any cycle, verification); plan() plans the robots of a
scenario. Arrays returned view the engine's memory (read-only, no copy) and keep it
alive. Bad input raises ValueError with the command line's one-line message; a bug of
ours raises RuntimeError. Ctrl-C stops a run between cycles (KeyboardInterrupt) and
leaves no run file. See docs/PYTHON.md.)";
  m.attr("__version__") = WENN_VERSION;
  // Quiet but for warnings, as the command line without -v; WENN_LOG_LEVEL as there.
  wenn::tools::set_up_logging(wenn::tools::log_level(std::getenv("WENN_LOG_LEVEL"), 0));

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wenn::input_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const wenn::run_file_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const wenn::run_file_write_error& e) {
      // The system refused a write (a full disk): exit 5 at the command line, no bug.
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const py::builtin_exception&) {
      throw; // pybind11's own (cast errors and the like)
    } catch (const std::bad_alloc&) {
      throw; // MemoryError
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("internal error: ") + e.what()).c_str());
    }
  });
  verify_error =
      py::exception<wenn::tools::field_verdict>(m, "VerifyError", PyExc_Exception).release();
  m.attr("VerifyError").attr("__doc__") =
      "A run file differs from its re-simulation; the message names the first difference.";

  py::class_<state, std::shared_ptr<state>>(m, "State", R"(A field at one cycle K.

Arrays are read-only views, indexed like the run file's: activation and slots have the
field's shape, weights one more axis of the neighbourhood's slots, neurons and
wavefront(k) hold C-order linear indices (numpy.unravel_index gives coordinates).)")
      .def_property_readonly(
          "field", [](const state& s) { return s.field; }, "The field's name in its run file.")
      .def_property_readonly(
          "shape", [](const state& s) { return py::tuple(py::cast(s.dims)); },
          "The field's extent per axis.")
      .def_property_readonly(
          "cycles", [](const state& s) { return s.cycles(); },
          "K, the wavefronts so far: the state is that after wavefronts 0..K-1.")
      .def_property_readonly(
          "activation", array_property(&state::activation, field_shape),
          "int32 per neuron: 0 at rest, the wavefront it turned active in plus 1 when active.")
      .def_property_readonly(
          "weights",
          [](py::object self) {
            state& s = self_state(self);
            if (!s.dense_made) {
              const auto n = static_cast<std::size_t>(s.connectivity);
              s.dense.assign(static_cast<std::size_t>(s.size()) * n, 0);
              for (std::size_t i = 0; i < static_cast<std::size_t>(s.size()); ++i)
                if (const auto k = s.connection(i); k > 0) s.dense[i * n + k - 1] = 1;
              s.dense_made = true;
            }
            return view(self, s.dense.data(), weights_shape(s));
          },
          "uint8 weight vector w_i per neuron (last axis: the neighbourhood's slots), made "
          "from the connections on first use.")
      .def_property_readonly(
          "connections",
          [](py::object self) {
            const state& s = self_state(self);
            if (s.conn_width == 1)
              return view(self, static_cast<const std::uint8_t*>(s.conn), s.dims);
            return view(self, static_cast<const std::uint16_t*>(s.conn), s.dims);
          },
          "uint8 per neuron (uint16 when the neighbourhood has 255 slots or more): 0 for "
          "none, k for the one adapted connection, from neighbour i_k (slot k - 1); the "
          "field's own storage.")
      .def_property_readonly(
          "slots",
          [](py::object self) {
            state& s = self_state(self);
            if (!s.slots_made) {
              s.slots.resize(static_cast<std::size_t>(s.size()));
              for (std::size_t i = 0; i < s.slots.size(); ++i)
                s.slots[i] = static_cast<std::int16_t>(s.connection(i)) - 1;
              s.slots_made = true;
            }
            return view(self, s.slots.data(), s.dims);
          },
          "int16 per neuron: the slot of its one adapted connection, -1 for none (connections "
          "minus 1).")
      .def_property_readonly("occupancy", array_property(&state::occupancy, field_shape),
                             "uint8 per neuron: 1 where blocked.")
      .def_property_readonly(
          "offsets", array_property(&state::offsets, offsets_size),
          "int64, cycles + 1 values: wavefront k is neurons[offsets[k]:offsets[k + 1]].")
      .def_property_readonly(
          "neurons", array_property(&state::neurons, neurons_size),
          "int64: every wavefront's neurons, one after the other, each wavefront ascending.")
      .def(
          "wavefront",
          [](py::object self, index_t k) {
            const state& s = self_state(self);
            if (k < 0 || k >= s.cycles())
              throw py::index_error("wavefront " + std::to_string(k) + ": expected 0 <= k < " +
                                    std::to_string(s.cycles()));
            return view(self, s.neurons + s.offsets[k],
                        static_cast<py::ssize_t>(s.offsets[k + 1] - s.offsets[k]));
          },
          py::arg("k"),
          "The neurons (linear indices, ascending) that turned active in cycle k + 1.")
      .def_property_readonly(
          "attributes", [](const state& s) { return attributes_of(s.meta); },
          "The field's attributes as the run file stores them (dims, periodic, goal, mode, ...).");

  py::class_<run_state, state, std::shared_ptr<run_state>>(m, "Run",
                                                           "A simulated field: a State with how "
                                                           "its run ended.")
      .def_property_readonly(
          "status", [](const run_state& s) { return status_text(s.result.status); },
          "'equilibrium', 'cycle_budget' (max_cycles reached) or 'cancelled' (on_cycle "
          "returned False).")
      .def_property_readonly(
          "cycles_run", [](const run_state& s) { return s.result.cycles_run; },
          "Cycles evaluated, the equilibrium cycle (which adds no wavefront) included.")
      .def_property_readonly(
          "active", [](const run_state& s) { return s.result.active; }, "Active neurons.")
      .def_property_readonly(
          "neuron_updates", [](const run_state& s) { return s.result.neuron_updates; },
          "Neuron updates the stepper evaluated.")
      .def_property_readonly(
          "field_seconds", [](const run_state& s) { return s.field_seconds; },
          "Wall time of the run alone, as `wenn simulate` reports it.");

  m.def("simulate", &simulate, py::arg("occupancy"), py::arg("goal"), py::kw_only(),
        py::arg("mode") = "event", py::arg("threads") = py::none(), py::arg("neighbourhood") = 1,
        py::arg("periodic") = py::none(), py::arg("max_cycles") = py::none(),
        py::arg("out") = py::none(), py::arg("on_cycle") = py::none(), py::arg("compress") = "none",
        py::arg("max_memory") = py::none(),
        R"(Run a SAPF field over an occupancy array until equilibrium.

occupancy: numpy bool or uint8 array of any rank (1-16), non-zero where a neuron is
    blocked, indexed like the run file's arrays (a map's [x, y]).
goal: index tuple of the goal neuron, a free cell.
mode: 'event' (the neurons next to the wave) or 'sweep' (every neuron every cycle);
    both give the same field.
threads: worker threads; None for all cores.
neighbourhood: K, every k-neighbour with k <= K (1: 2 x rank neighbours).
periodic: one bool per axis (a wrapping axis needs at least 3 cells); None for none.
max_cycles: stop after this many cycles (status 'cycle_budget'); None: equilibrium.
out: also write the run file, exactly as `wenn simulate` does (field 'map').
on_cycle: called as on_cycle(cycle, wavefront_size) after each cycle that produced a
    wavefront; returning False stops the run (status 'cancelled', no run file).
compress: the run file's wavefront log, 'none' or 'lz4' (`wenn simulate --compress`).
max_memory: refuse (ValueError, before allocating) a field that would need more: bytes
    as an int, or a str as `wenn simulate --max-memory` takes it ('8G', '512M'); None:
    the available memory.

The GIL is released while the field runs. Raises ValueError for bad input and
KeyboardInterrupt on Ctrl-C (between cycles; no run file is written).)");

  py::class_<run_file>(m, "RunFile", "A run file (docs/RUN_FILE.md), from wenn.open().")
      .def_property_readonly(
          "path", [](const run_file& rf) { return rf.path; }, "The file's path.")
      .def_property_readonly(
          "fields", [](const run_file& rf) { return wenn::run_file_reader(rf.path).field_names(); },
          "The names of its fields.")
      .def_property_readonly(
          "format_version",
          [](const run_file& rf) { return wenn::run_file_reader(rf.path).format_version(); })
      .def_property_readonly(
          "wenn_version",
          [](const run_file& rf) { return wenn::run_file_reader(rf.path).wenn_version(); })
      .def_property_readonly(
          "command_line",
          [](const run_file& rf) { return wenn::run_file_reader(rf.path).command_line(); })
      .def_property_readonly(
          "scenario", [](const run_file& rf) { return wenn::run_file_reader(rf.path).scenario(); },
          "The scenario text of a planning run, else None.")
      .def(
          "attributes",
          [](const run_file& rf, const std::optional<std::string>& field) {
            return attributes_of(wenn::field_log_reader(rf.path, field_name(rf, field)).meta());
          },
          py::arg("field") = py::none(),
          "A field's attributes (the file's only field when field is None).")
      .def(
          "path_rows",
          [](const run_file& rf, const std::string& robot, const std::string& kind) -> py::object {
            const auto rows = wenn::tools::read_path(wenn::run_file_reader(rf.path), robot, kind);
            if (!rows) return py::none();
            return rows_array(*rows, kind == "carlike" ? 4 : 3);
          },
          py::arg("robot") = "robot_1", py::arg("kind") = "holonomic",
          "/paths/<robot>/<kind> as rows (x, y, theta[, direction]), or None.")
      .def("replay", &replay_state, py::arg("cycle") = py::none(), py::kw_only(),
           py::arg("field") = py::none(),
           R"(The field at cycle K (default: the end of the log) from the file alone.

Cycle K is the state after wavefronts 0..K-1: 0 the resting field. Reads only the first K
wavefronts. Raises ValueError for a K outside [0, C] or a damaged file.)")
      .def("verify", &verify,
           R"(Simulate every field again from what the file stores and compare bit for bit.

Returns the 'verified: ...' line of each field, as `wenn verify` prints them; raises
VerifyError naming the first difference, ValueError for a damaged file.)")
      .def("__repr__", [](const run_file& rf) { return "<wenn.RunFile '" + rf.path + "'>"; });

  m.def("open", &open_run_file, py::arg("path"),
        "Open a run file, with the checks of every command (ValueError for a missing, "
        "foreign, truncated or other-version file).");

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
  m.def(
      "_throw",
      [](const std::string& kind, const std::string& message) {
        if (kind == "logic_error") throw wenn::logic_error(message);
        if (kind == "input_error") throw wenn::input_error(message);
        if (kind == "run_file_error") throw wenn::run_file_error(message);
        if (kind == "run_file_write_error") throw wenn::run_file_write_error(message);
        if (kind == "runtime_error") throw std::runtime_error(message);
        if (kind == "bad_alloc") throw std::bad_alloc();
        bad("_throw: expected logic_error, input_error, run_file_error, run_file_write_error, "
            "runtime_error or bad_alloc, got '" +
            kind + "'");
      },
      py::arg("kind"), py::arg("message"),
      "Private, for the tests: throws the C++ error `kind` (logic_error, input_error, "
      "run_file_error, run_file_write_error, runtime_error, bad_alloc) with `message`, to "
      "see what Python gets.");
}
