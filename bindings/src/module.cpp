#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/redundancy.hpp"
#include "vamm/status.hpp"
#include "vamm/version.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_core, m) {
  m.doc() = "vamm: variable admittance control for mobile manipulators (C++ core)";
  m.attr("__version__") = VAMM_VERSION_STRING;

  // Registered first: every other binding returns it.
  py::enum_<vamm::Status>(m, "Status", "Result of a hot-path call; anything but OK commanded zero velocity.")
      .value("OK", vamm::Status::Ok)
      .value("NON_FINITE_INPUT", vamm::Status::NonFiniteInput)
      .value("INVALID_TIME_STEP", vamm::Status::InvalidTimeStep)
      .value("INVALID_CONFIGURATION", vamm::Status::InvalidConfiguration)
      .value("NUMERICAL_FAILURE", vamm::Status::NumericalFailure)
      .def("__str__", [](vamm::Status s) { return vamm::to_string(s); })
      .def_property_readonly("ok", [](vamm::Status s) { return vamm::ok(s); });
  // Also first: the resolution's and the controller's constructors take it as a default argument.
  py::enum_<vamm::LimitHandling>(
      m, "LimitHandling",
      "How the resolution keeps v within its bounds: SCALE the levels (lowest first, each keeps its\n"
      "direction), or SATURATE_IN_NULL_SPACE: hold the input most over its bound at it, take it out of\n"
      "every level and re-solve (the rest carry its share), while the EE level stays undamped; what still\n"
      "does not fit is scaled.")
      .value("SCALE", vamm::LimitHandling::Scale)
      .value("SATURATE_IN_NULL_SPACE", vamm::LimitHandling::SaturateInNullSpace);

  vamm::python::bind_all(m);
}
