#pragma once
// What the files of the Python module `wenn` share (docs/PYTHON.md): arguments converted
// with the command line's messages, the field runner that releases the GIL and checks
// Ctrl-C between cycles, and a field's arrays shown to numpy as read-only views. Each
// topic registers itself: register_state (State, Run, simulate), register_run_file
// (open, RunFile, VerifyError), register_plan (plan, Plan, Robot, Coordination).
#include "wenn/engine/errors.hpp"
#include "wenn/engine/run.hpp"
#include "wenn/engine/stop_point.hpp"
#include "wenn/runfile/run_file.hpp"
#include "wenn/sapf/setup.hpp"
#include "wenn/tools/memory.hpp"
#include "wenn/tools/simulate.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace wenn::python {

namespace py = pybind11;

void register_state(py::module_& m);
void register_run_file(py::module_& m);
void register_plan(py::module_& m);

// ---------------------------------------------------------------------------------------
// Arguments

[[noreturn]] void bad(const std::string& msg);
// A tuple of integers (Python ints or numpy integers, not floats), named `what` in errors.
std::vector<std::int64_t> index_tuple(py::handle obj, const char* what);
stepper_mode mode_of(const std::string& mode);
// max_memory: None (the available memory), bytes as an int, or the command line's text
// ("8G"); checked where the command line checks --max-memory, with its message.
tools::memory_limit max_memory_of(py::handle max_memory);
run_file_options file_options_of(const std::string& compress);
int threads_of(const std::optional<int>& threads);
// The run file's command_line attribute for a file written from Python.
std::string python_command_line(const char* function);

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

  tools::field_runner runner() {
    return [this](sapf::sapf_field& f, const execution_context& ctx, run_options opt, index_t) {
      opt.on_cycle = [this](const cycle_report& r) { return between_cycles(r); };
      return run(f, ctx, opt);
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
  bool between_cycles(const cycle_report& r) {
    stop_point("wavefront", r.wavefronts); // a test's moment (stop_point.hpp)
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

using tools::reserved_log;

// A field at some cycle: what State (replay) and Run (simulate, plan) show. The arrays
// point into memory owned by `owner`; numpy arrays keep the State's Python object, and
// so the owner, alive.
struct state {
  virtual ~state() = default;
  std::shared_ptr<void> owner;
  std::string field;
  field_meta meta; // cycles = the wavefronts here
  std::vector<py::ssize_t> dims;
  int connectivity = 0;
  const std::int32_t* activation = nullptr;
  // The connections, as the field or the file holds them: one per neuron, 0 for none, k
  // for the connection from neighbour i_k; uint8 (conn_width 1) or uint16 (2).
  const void* conn = nullptr;
  int conn_width = 1;
  const std::uint8_t* occupancy = nullptr;
  // The wavefront log's neurons as the run file stores them: uint32 (neurons_width 4) in
  // a field of at most 2^32 neurons, int64 (8) beyond.
  const void* neurons = nullptr;
  int neurons_width = 8;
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
  run_result result;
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

py::dict attributes_of(const field_meta& m);
const char* status_text(run_status s);
py::array rows_array(const std::vector<double>& rows, py::ssize_t columns);

// Everything a run leaves (the field, its log) owned by one object.
template <class Owner>
std::shared_ptr<run_state> run_state_of(std::shared_ptr<Owner> owner, sapf::sapf_field& f,
                                        const reserved_log& log, field_meta meta,
                                        const run_result& result, std::string name) {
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
  if (log.narrow()) {
    s->neurons = log.narrow_entries().data();
    s->neurons_width = 4;
  } else {
    s->neurons = log.wide_entries().data();
  }
  s->offsets = log.offsets.data();
  s->result = result;
  s->owner = std::move(owner);
  return s;
}

inline state& self_state(py::handle self) {
  return self.cast<state&>();
}

} // namespace wenn::python
