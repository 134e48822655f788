#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/status.hpp"

namespace py = pybind11;

void vamm::python::bind_status(py::module_& m) {
  py::enum_<Status>(m, "Status", "Result of a hot-path call; anything but OK commanded zero velocity.")
      .value("OK", Status::Ok)
      .value("NON_FINITE_INPUT", Status::NonFiniteInput)
      .value("INVALID_TIME_STEP", Status::InvalidTimeStep)
      .value("INVALID_CONFIGURATION", Status::InvalidConfiguration)
      .value("NUMERICAL_FAILURE", Status::NumericalFailure)
      .def("__str__", [](Status s) { return to_string(s); })
      .def_property_readonly("ok", [](Status s) { return ok(s); });
}
