// wenn.simulate, and State and Run: a field's arrays as read-only numpy views.
#include "common.hpp"

#include "wenn/tools/simulate.hpp"

namespace wenn::python {
namespace {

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

// Entries [first, first + n) of a State's wavefront log, in the type it holds them.
py::array neurons_view(py::handle self, index_t first, py::ssize_t n) {
  const state& s = self_state(self);
  if (s.neurons_width == 4)
    return view(self, static_cast<const std::uint32_t*>(s.neurons) + first, n);
  return view(self, static_cast<const index_t*>(s.neurons) + first, n);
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
    std::unique_ptr<tools::simulation> sim;
    reserved_log log;
  };
  auto owner = std::make_shared<owner_t>();
  tools::simulation_request rq;
  rq.grid = shape(dims, wrap);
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
  rq.log = &owner->log;
  python_runner pr(std::move(on_cycle));
  rq.runner = pr.runner();
  {
    py::gil_scoped_release nogil;
    owner->sim = tools::simulate(rq);
  }
  pr.rethrow();
  auto& sim = *owner->sim;
  auto s = run_state_of(owner, sim.field, owner->log, sim.meta, sim.result, "map");
  s->field_seconds = sim.field_seconds;
  return s;
}

} // namespace

void register_state(py::module_& m) {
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
          "neurons",
          [](py::object self) { return neurons_view(self, 0, neurons_size(self_state(self))); },
          "uint32 (int64 in a field of more than 2^32 neurons), as the run file stores them: "
          "every wavefront's neurons, one after the other, each wavefront ascending.")
      .def(
          "wavefront",
          [](py::object self, index_t k) {
            const state& s = self_state(self);
            if (k < 0 || k >= s.cycles())
              throw py::index_error("wavefront " + std::to_string(k) + ": expected 0 <= k < " +
                                    std::to_string(s.cycles()));
            return neurons_view(self, s.offsets[k],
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
}

} // namespace wenn::python
