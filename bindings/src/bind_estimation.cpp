// vamm.WrenchEstimator: the end-effector wrench from the Gen3's joint torques (Sec. 4.1), as the
// harness uses it, for scripts that bring their own torques (a real robot's log, another simulator).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/estimation.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

constexpr int kGen3Joints = 7;
using Config = WrenchEstimatorConfig<double>;
using Estimator = WrenchEstimator<double, kGen3Joints>;

void bind_config(py::module_& m) {
  py::class_<Config>(m, "WrenchEstimatorConfig",
                     "Damped (J^T)^+ and low-pass filter of the joint-torque wrench estimate.")
      .def(py::init<>())
      .def_readwrite("damping_threshold", &Config::damping_threshold,
                     "sigma_min of J below which damping acts (adaptive DLS).")
      .def_readwrite("max_damping", &Config::max_damping, "lambda at sigma_min = 0.")
      .def_readwrite("cutoff_hz", &Config::cutoff_hz, "First-order low-pass cutoff (Hz); 0: no filter.");
}

}  // namespace

void bind_estimation(py::module_& m) {
  bind_config(m);
  py::class_<Estimator>(m, "WrenchEstimator",
                        "f_ext = (J J^T + lambda^2 I)^-1 J (tau_model - tau_measured), filtered: the wrench\n"
                        "the environment exerts on the robot at the tool point, world axes, [f; tau].")
      .def(py::init<const Config&>(), py::arg("config") = Config(),
           "Validates the configuration (ValueError names a bad field).")
      .def("reset", &Estimator::reset, "Forget the filter state.")
      .def(
          "update",
          [](Estimator& estimator, const Estimator::JointVector& tau_measured,
             const Estimator::JointVector& tau_model, const Estimator::Jacobian& jacobian, double dt) {
            return estimator.update(tau_measured, tau_model, jacobian, dt);
          },
          py::arg("tau_measured"), py::arg("tau_model"), py::arg("jacobian"), py::arg("dt"),
          "One sample: measured and model joint torques (7,), the tool Jacobian (6, 7) rows [v; w].\n"
          "Returns the Status; on any error the estimate and the filter are left as they were.")
      .def(
          "set_torque_offset",
          [](Estimator& estimator, const Estimator::JointVector& offset) {
            return estimator.set_torque_offset(offset);
          },
          py::arg("offset"),
          "Joint torque offset (7,) subtracted from every residual tau_model - tau_measured: the\n"
          "joint-space tare, typically the mean of `residual` at rest, nothing touching the tool.\n"
          "reset() keeps it; the estimate moves with it at once.\n"
          "Returns the Status; NON_FINITE_INPUT leaves the offset as it was.")
      .def_property_readonly("torque_offset", &Estimator::torque_offset, "The joint torque offset (7,).")
      .def(
          "set_torque_sensitivity",
          [](Estimator& estimator, const Estimator::JointVector& sensitivity) {
            require(estimator.set_torque_sensitivity(sensitivity));
          },
          py::arg("sensitivity"),
          "The sensors' sensitivities k (7,), divided out of the readings (TorqueSensitivityCalibration).\n"
          "reset() keeps them; the estimate moves with them at once; tare after it. ValueError names a\n"
          "value that is not finite and > 0, and nothing changes.")
      .def_property_readonly("torque_sensitivity", &Estimator::torque_sensitivity,
                             "The sensitivities divided out (7,); ones until set.")
      .def_property_readonly("residual", &Estimator::residual,
                             "tau_model - tau_measured / k of the last update, before the offset is removed.")
      .def_property_readonly("wrench", &Estimator::wrench, "Filtered estimate [f; tau].")
      .def_property_readonly("raw_wrench", &Estimator::raw_wrench, "The estimate before the filter.")
      .def_property_readonly("sigma_min", &Estimator::sigma_min, "Smallest singular value of J, last update.")
      .def_property_readonly("damping", &Estimator::damping, "lambda of the last update.")
      .def_property_readonly("config", &Estimator::config);
}

}  // namespace vamm::python
