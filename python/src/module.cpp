// The `repmon._repmon` extension: repmon's errors as Python exceptions, then each area's
// functions. The package `repmon` (repmon/__init__.py) re-exports them.

#include "bindings.hpp"
#include "repmon/error.hpp"

namespace repmon::python {
namespace {

// InputError -> ValueError with the CLI's message; solver failures -> RuntimeError; I/O ->
// OSError; a signal during a long call -> KeyboardInterrupt.
void TranslateErrors() {
  py::register_exception_translator([](std::exception_ptr failure) {
    try {
      if (failure) std::rethrow_exception(failure);
    } catch (const repmon::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const repmon::Interrupted&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const repmon::IoError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const repmon::Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

}  // namespace
}  // namespace repmon::python

PYBIND11_MODULE(_repmon, m) {
  m.doc() = "repmon's C++ core: density estimates, distances, CUSUM, weighting, simulation";
  // The CMake project's version, as `repmon --version` prints it.
  m.attr("__version__") = REPMON_VERSION_STRING;
  repmon::python::TranslateErrors();
  repmon::python::RegisterMonitor(m);
  repmon::python::RegisterSimulation(m);
}
