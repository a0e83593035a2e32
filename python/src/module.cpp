// The Python module `wenn` (docs/PYTHON.md): the simulator, the run file and the
// planner from Python and numpy. What it shares with the command line lives in
// tools/common (wenn_tools); this file converts arguments, releases the GIL around the
// engine, hands Ctrl-C and on_cycle through between cycles, and shows the engine's
// arrays to numpy without copying them.
// Each topic registers itself from its own file (common.hpp); this one sets up the
// module, its logging and the one translation of wenn's error kinds to Python's types.
#include "common.hpp"

#include "wenn/tools/logging.hpp"
#include "wenn/tools/verify.hpp"

#include <cstdlib>
#include <new>
#include <stdexcept>

namespace py = pybind11;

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
    } catch (const wenn::error& e) {
      // The one place wenn's error kinds become Python's exception types.
      switch (e.kind()) {
      case wenn::error_kind::input:
      case wenn::error_kind::run_file:
        PyErr_SetString(PyExc_ValueError, e.what());
        return;
      case wenn::error_kind::write:
        // The system refused a write (a full disk): exit 5 at the command line, no bug.
        PyErr_SetString(PyExc_OSError, e.what());
        return;
      case wenn::error_kind::internal:
        break;
      }
      PyErr_SetString(PyExc_RuntimeError, (std::string("internal error: ") + e.what()).c_str());
    } catch (const py::builtin_exception&) {
      throw; // pybind11's own (cast errors and the like)
    } catch (const std::bad_alloc&) {
      throw; // MemoryError
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, (std::string("internal error: ") + e.what()).c_str());
    }
  });
  wenn::python::register_state(m);
  wenn::python::register_run_file(m);
  wenn::python::register_plan(m);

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
        wenn::python::bad(
            "_throw: expected logic_error, input_error, run_file_error, run_file_write_error, "
            "runtime_error or bad_alloc, got '" +
            kind + "'");
      },
      py::arg("kind"), py::arg("message"),
      "Private, for the tests: throws the C++ error `kind` (logic_error, input_error, "
      "run_file_error, run_file_write_error, runtime_error, bad_alloc) with `message`, to "
      "see what Python gets.");
}
