// vamm.SwingReplanner: the door's swing re-planned online about the hinge fitted to the held handle.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/swing_replanner.hpp"

namespace py = pybind11;

namespace vamm::python {

void bind_swing_replanner(py::module_& m) {
  using Config = SwingReplannerConfig<double>;
  using Replanner = SwingReplanner<double>;
  using Sequencer = DoorSequencer<double, kPythonObstacles>;
  py::class_<Config>(m, "SwingReplannerConfig", "The hinge fit's readiness and the re-plan's blend.")
      .def(py::init<>())
      .def_readwrite("estimator", &Config::estimator, "HingeEstimatorConfig of the fit")
      .def_readwrite("blend_duration", &Config::blend_duration,
                     "the re-plan's minimum-jerk blend [s]: 2 s, slow against the held tool's contact mode");

  py::class_<Replanner>(m, "SwingReplanner",
                        "Phase E's swing re-planned once, online, about the door re-anchored on the hinge\n"
                        "fitted to the lever axis point the held tool implies (HingeEstimator,\n"
                        "door_about_hinge, DoorSequencer.replan_swing).")
      .def(py::init<const Door<double>&, const Config&>(), py::arg("estimate"), py::arg("config") = Config(),
           "estimate: the door the sequencer was planned from. ValueError names a bad field.")
      .def(
          "update",
          [](Replanner& r, Sequencer& sequencer, const Eigen::Vector3d& position,
             const Eigen::Vector4d& wxyz) {
            return r.update(sequencer, Pose<double>{position, from_wxyz(wxyz)});
          },
          py::arg("sequencer"), py::arg("tool_position"), py::arg("tool_orientation"),
          "One cycle, after the sequencer's update: the measured tool pose on the bar (plan frame: less any\n"
          "offset the caller adds to the sequencer's reference; quaternion wxyz). Status.")
      .def_property_readonly("replanned", &Replanner::replanned)
      .def_property_readonly("replan_status", &Replanner::replan_status, "PlanStatus of the latest attempt")
      .def_property_readonly("replan_door_angle", &Replanner::replan_door_angle,
                             "the door reference at the re-plan [rad]; the door: DoorSequencer.swing_door")
      .def_property_readonly("closed_lever_axis_point", &Replanner::closed_lever_axis_point,
                             "the lever axis point as E started (plan frame)")
      .def_property_readonly("estimator", &Replanner::estimator, py::return_value_policy::reference_internal)
      .def_property_readonly("config", &Replanner::config);
}

}  // namespace vamm::python
