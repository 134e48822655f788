#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/version.hpp"

PYBIND11_MODULE(_core, m) {
  m.doc() = "vamm: variable admittance control for mobile manipulators (C++ core)";
  m.attr("__version__") = VAMM_VERSION_STRING;
  vamm::python::bind_status(m);
}
