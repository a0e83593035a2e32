// The module's shared pieces (common.hpp): arguments, attributes, rows.
#include "common.hpp"

namespace wenn::python {

[[noreturn]] void bad(const std::string& msg) {
  throw input_error(msg);
}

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

stepper_mode mode_of(const std::string& mode) {
  const auto m = parse_stepper_mode(mode);
  if (!m) bad("mode: expected sweep or event, got '" + mode + "'");
  return *m;
}

tools::memory_limit max_memory_of(py::handle max_memory) {
  if (max_memory.is_none()) return {"", "max_memory"};
  if (py::isinstance<py::str>(max_memory)) return {max_memory.cast<std::string>(), "max_memory"};
  if (py::isinstance<py::int_>(max_memory) && !py::isinstance<py::bool_>(max_memory))
    return {py::str(max_memory).cast<std::string>(), "max_memory"};
  bad("max_memory: expected a size in bytes (an int) or a str such as '8G', got " +
      std::string(py::str(py::type::of(max_memory).attr("__name__"))));
}

run_file_options file_options_of(const std::string& compress) {
  const auto c = parse_wavefront_compression(compress);
  if (!c) bad("compress: expected none or lz4, got '" + compress + "'");
  return {*c};
}

int threads_of(const std::optional<int>& threads) {
  if (threads && *threads < 1)
    bad("threads: expected a positive number, got " + std::to_string(*threads));
  return threads.value_or(0);
}

std::string python_command_line(const char* function) {
  std::string s = "wenn.";
  s += function;
  s += " from Python:";
  for (const auto& a : py::module_::import("sys").attr("argv")) {
    s += ' ';
    s += py::str(a).cast<std::string>();
  }
  return s;
}

py::dict attributes_of(const field_meta& m) {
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

const char* status_text(run_status s) {
  switch (s) {
  case run_status::equilibrium:
    return "equilibrium";
  case run_status::cycle_budget:
    return "cycle_budget";
  case run_status::cancelled:
    return "cancelled";
  }
  return "?";
}

py::array rows_array(const std::vector<double>& rows, py::ssize_t columns) {
  return py::array_t<double>(
      std::vector<py::ssize_t>{static_cast<py::ssize_t>(rows.size()) / columns, columns},
      rows.data());
}

} // namespace wenn::python
