// vamm.TorqueSensitivityCalibration: the joint torque sensors' sensitivity from a known load at a few
// rest poses (vamm/torque_sensitivity.hpp), for scripts calibrating a real robot from its logs.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/torque_sensitivity.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

constexpr int kGen3Joints = 7;
using Config = TorqueSensitivityConfig<double>;
using Calibration = TorqueSensitivityCalibration<double, kGen3Joints>;
using Vector = Calibration::JointVector;

Vector fit(const Calibration& calibration) {
  Vector sensitivity = Vector::Ones();
  require(calibration.fit(sensitivity));
  return sensitivity;
}

}  // namespace

void bind_torque_sensitivity(py::module_& m) {
  py::class_<Config>(m, "TorqueSensitivityConfig", "When a joint counts as identified, and the plausible k.")
      .def(py::init<>())
      .def_readwrite("min_load_torque", &Config::min_load_torque,
                     "Root sum of squares over the poses of the load's torques on a joint (N m) from which\n"
                     "its sensitivity is fitted; below it k stays 1.")
      .def_readwrite("max_sensitivity_error", &Config::max_sensitivity_error,
                     "A fitted |k - 1| above this fails the fit (a wrong load or a faulty sensor).");
  py::class_<Calibration>(m, "TorqueSensitivityCalibration",
                          "Joint torque sensors' sensitivity k from a known load: at poses held at rest,\n"
                          "the readings' change when the load is hung, against the load's torques -J^T w\n"
                          "plus the model's change over the sag; k_j = sum(w d e) / sum(w e^2) per joint.")
      .def(py::init<const Config&>(), py::arg("config") = Config(),
           "Validates the configuration (ValueError names a bad field).")
      .def(
          "add_pose",
          [](Calibration& calibration, const Vector& unloaded_measured, const Vector& unloaded_model,
             const Vector& loaded_measured, const Vector& loaded_model, const Calibration::Jacobian& jacobian,
             const Calibration::Wrench& load, double unloaded_samples, double loaded_samples) {
            return calibration.add_pose({unloaded_measured, unloaded_model, unloaded_samples},
                                        {loaded_measured, loaded_model, loaded_samples}, jacobian, load);
          },
          py::arg("unloaded_measured"), py::arg("unloaded_model"), py::arg("loaded_measured"),
          py::arg("loaded_model"), py::arg("jacobian"), py::arg("load"), py::arg("unloaded_samples") = 1.0,
          py::arg("loaded_samples") = 1.0,
          "One pose at rest (or one instant of a motion run without and with the load): the readings and\n"
          "model torques (7,) without and with the load, each the mean of *_samples instants (the pair's\n"
          "weight in the fit), the tool Jacobian (6, 7) rows [v; w], and the wrench the load exerts on\n"
          "the robot at the tool point (world axes). Returns the Status; NON_FINITE_INPUT (also for a\n"
          "count of samples that is not > 0) changes nothing.")
      .def("fit", &fit,
           "k per joint (7,), 1 where not identified. ValueError, naming the joint, if a k is further\n"
           "from 1 than max_sensitivity_error.")
      .def("identified", &Calibration::identified, py::arg("joint"), "Whether joint (0-based) is fitted.")
      .def_property_readonly("load_torque", &Calibration::load_torque,
                             "Root sum of squares of the expected torque changes per joint (N m).")
      .def_property_readonly("poses", &Calibration::poses)
      .def("reset", &Calibration::reset, "Forget every pose.")
      .def_property_readonly("config", &Calibration::config);
}

}  // namespace vamm::python
