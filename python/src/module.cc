// formsim._formsim: the public C++ API (formsim/formsim.h) for Python; the formsim package
// (python/formsim) is its surface.
#include <pybind11/pybind11.h>

#include "bindings.h"
#include "formsim/error.h"

namespace py = pybind11;

PYBIND11_MODULE(_formsim, m) {
  m.doc() = "formsim's C++ API (use the formsim package)";
  auto& error = py::register_exception<formsim::Error>(m, "Error");
  // Registered after Error so that its translator is tried first.
  py::register_exception<formsim::InputError>(m, "InputError", error.ptr());
  formsim::python::bind_types(m);
  formsim::python::bind_trial(m);
}
