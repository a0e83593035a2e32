// wenn.open: RunFile (attributes, paths, replay at any cycle, verify) and VerifyError.
#include "common.hpp"

#include "wenn/runfile/replay.hpp"
#include "wenn/tools/paths.hpp"
#include "wenn/tools/replay.hpp"
#include "wenn/tools/verify.hpp"

namespace wenn::python {
namespace {

struct run_file {
  std::string path;
};

run_file open_run_file(const std::filesystem::path& path) {
  (void)run_file_reader(path); // the same checks as every command's
  return {path.string()};
}

std::string field_name(const run_file& rf, const std::optional<std::string>& field) {
  return tools::choose_field(rf.path, field.value_or(""), "field=");
}

std::shared_ptr<state> replay_state(const run_file& rf, std::optional<index_t> cycle,
                                    const std::optional<std::string>& field) {
  const std::string name = field_name(rf, field);
  struct owner_t {
    std::vector<std::int32_t> activation;
    std::vector<std::uint8_t> occupancy;
    std::vector<std::uint16_t> connections;
    replayed_state replayed;
    std::vector<std::uint32_t> narrow_neurons;
  };
  auto owner = std::make_shared<owner_t>();
  auto s = std::make_shared<state>();
  {
    py::gil_scoped_release nogil;
    const field_log_reader log(rf.path, name);
    const index_t C = log.cycles();
    if (cycle) tools::check_cycle(rf.path, name, C, *cycle, "cycle");
    owner->replayed = replay(log, cycle.value_or(C));
    owner->activation = replayed_activation(log, owner->replayed);
    owner->connections = replayed_weights(log, owner->replayed);
    owner->occupancy = log.read_occupancy();
    s->meta = log.meta();
    // The file keeps each neuron's connection; SAPF's learning makes that one weight 1 and
    // the others 0 (eq. 3.10), which gives the full weight vectors back when asked.
    s->connectivity = connectivity_of(s->meta);
  }
  s->field = name;
  s->meta.cycles = owner->replayed.cycle;
  for (const auto d : s->meta.dims) s->dims.push_back(static_cast<py::ssize_t>(d));
  s->activation = owner->activation.data();
  s->conn = owner->connections.data();
  s->conn_width = 2;
  s->occupancy = owner->occupancy.data();
  // As the file stores them: uint32 in a field of at most 2^32 neurons.
  if (narrow_wavefront_indices(s->size())) {
    owner->narrow_neurons.assign(owner->replayed.neurons.begin(), owner->replayed.neurons.end());
    owner->replayed.neurons = {};
    s->neurons = owner->narrow_neurons.data();
    s->neurons_width = 4;
  } else {
    s->neurons = owner->replayed.neurons.data();
  }
  s->offsets = owner->replayed.offsets.data();
  s->owner = owner;
  return s;
}

py::handle verify_error;

py::list verify(const run_file& rf) {
  std::vector<tools::field_verdict> verdicts;
  python_runner pr(py::none{});
  {
    py::gil_scoped_release nogil;
    verdicts = tools::verify_file(rf.path, pr.runner());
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

} // namespace

void register_run_file(py::module_& m) {
  verify_error = py::exception<tools::field_verdict>(m, "VerifyError", PyExc_Exception).release();
  m.attr("VerifyError").attr("__doc__") =
      "A run file differs from its re-simulation; the message names the first difference.";
  py::class_<run_file>(m, "RunFile", "A run file (docs/RUN_FILE.md), from wenn.open().")
      .def_property_readonly(
          "path", [](const run_file& rf) { return rf.path; }, "The file's path.")
      .def_property_readonly(
          "fields", [](const run_file& rf) { return run_file_reader(rf.path).field_names(); },
          "The names of its fields.")
      .def_property_readonly(
          "format_version",
          [](const run_file& rf) { return run_file_reader(rf.path).format_version(); })
      .def_property_readonly(
          "wenn_version",
          [](const run_file& rf) { return run_file_reader(rf.path).wenn_version(); })
      .def_property_readonly(
          "command_line",
          [](const run_file& rf) { return run_file_reader(rf.path).command_line(); })
      .def_property_readonly(
          "scenario", [](const run_file& rf) { return run_file_reader(rf.path).scenario(); },
          "The scenario text of a planning run, else None.")
      .def(
          "attributes",
          [](const run_file& rf, const std::optional<std::string>& field) {
            return attributes_of(field_log_reader(rf.path, field_name(rf, field)).meta());
          },
          py::arg("field") = py::none(),
          "A field's attributes (the file's only field when field is None).")
      .def(
          "path_rows",
          [](const run_file& rf, const std::string& robot, const std::string& kind) -> py::object {
            const auto rows = tools::read_path(run_file_reader(rf.path), robot, kind);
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
}

} // namespace wenn::python
