// vamm.HingeEstimator: a door's hinge from the path of the grasped handle (least-squares circle).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/hinge_estimator.hpp"

namespace py = pybind11;

namespace vamm::python {

void bind_hinge_estimator(py::module_& m) {
  using Config = HingeEstimatorConfig<double>;
  using Estimator = HingeEstimator<double>;
  py::class_<Config>(m, "HingeEstimatorConfig",
                     "When a hinge fit counts as ready, and which samples it takes.")
      .def(py::init<>())
      .def_readwrite("min_arc", &Config::min_arc, "Arc (rad) the samples must span about the centre: 15 deg.")
      .def_readwrite("min_travel", &Config::min_travel,
                     "Distance (m) from the first sample to the last the fit needs as well: 5 cm.")
      .def_readwrite("max_center_error", &Config::max_center_error,
                     "Standard error (m) of the centre the fit must be down to: 5 mm.")
      .def_readwrite("min_spacing", &Config::min_spacing,
                     "A sample closer than this (m) to the last one taken is skipped: 2 mm.");

  py::class_<Estimator>(m, "HingeEstimator",
                        "The least-squares circle (Kasa's fit) through a held point's horizontal path:\n"
                        "the hinge's axis (x, y) and the radius, accumulated sample by sample.")
      .def(py::init<const Config&>(), py::arg("config") = Config(),
           "Validates the configuration (ValueError names a bad field).")
      .def(
          "add", [](Estimator& estimator, const Estimator::Vector2& point) { return estimator.add(point); },
          py::arg("point"),
          "One position (x, y) of the held point. Returns the Status; NON_FINITE_INPUT changes nothing.")
      .def("reset", &Estimator::reset)
      .def_property_readonly("ready", &Estimator::ready, "The samples span min_arc about a fitted centre.")
      .def_property_readonly("center", &Estimator::center, "The fitted centre (x, y): the hinge axis.")
      .def_property_readonly("radius", &Estimator::radius)
      .def_property_readonly("arc", &Estimator::arc, "Arc (rad) from the first sample to the last.")
      .def_property_readonly("rms_distance", &Estimator::rms_distance,
                             "RMS distance of the samples from the circle, to first order.")
      .def_property_readonly("center_error", &Estimator::center_error,
                             "Standard error (m) of the centre from the residual, as if it were noise.")
      .def_property_readonly("samples", &Estimator::samples)
      .def_property_readonly("config", &Estimator::config);
}

}  // namespace vamm::python
