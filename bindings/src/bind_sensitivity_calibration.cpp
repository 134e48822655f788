// The harness's sensitivity calibration (vamm/sim/sensitivity_calibration.hpp) as
// vamm.sim.calibrate_torque_sensitivity, with its plan and result. Registered in the harness's
// submodule, after bind_sim; without MuJoCo there is nothing to bind.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

#ifdef VAMM_HAVE_SIM
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "vamm/sim/sensitivity_calibration.hpp"
#endif

namespace py = pybind11;

namespace vamm::python {

void bind_sensitivity_calibration(py::module_& m) {
#ifdef VAMM_HAVE_SIM
  using vamm::sim::SensitivityCalibrationPlan;
  using vamm::sim::SensitivityCalibrationResult;
  py::module_ sim = m.attr("_sim").cast<py::module_>();
  py::class_<SensitivityCalibrationPlan>(sim, "SensitivityCalibrationPlan",
                                         "Poses held at rest, a swing of joint 1, and the calibration\n"
                                         "mass hung at the tool.")
      .def(py::init<>())
      .def_static("gen3", &SensitivityCalibrationPlan::gen3,
                  "Five poses loading joints 2-7 of the Gen3 and three 2 s swings of joint 1;\n"
                  "2 kg on a 0.1 m bar along the tool's x.")
      .def_readwrite("poses", &SensitivityCalibrationPlan::poses, "Arm joint angles (7,) each, rad.")
      .def_readwrite("mass", &SensitivityCalibrationPlan::mass, "kg")
      .def_readwrite("offset", &SensitivityCalibrationPlan::offset,
                     "The mass's centre from the tool point, tool frame (m).")
      .def_readwrite("settle_time", &SensitivityCalibrationPlan::settle_time, "s before each reading")
      .def_readwrite("average_time", &SensitivityCalibrationPlan::average_time, "s of readings averaged")
      .def_readwrite("hold_gain", &SensitivityCalibrationPlan::hold_gain, "1/s, the joint position hold")
      .def_readwrite("swing_pose", &SensitivityCalibrationPlan::swing_pose,
                     "Arm joint angles (7,) the swing of joint 1 is about, rad.")
      .def_readwrite("swing_amplitude", &SensitivityCalibrationPlan::swing_amplitude,
                     "rad each way: q_1 = swing_pose[0] - swing_amplitude cos(2 pi t / swing_period)")
      .def_readwrite("swing_period", &SensitivityCalibrationPlan::swing_period, "s")
      .def_readwrite("swing_cycles", &SensitivityCalibrationPlan::swing_cycles,
                     "Periods swung without and then with the mass; 0: no swing, joint 1 keeps k = 1.")
      .def_readwrite("fit", &SensitivityCalibrationPlan::fit, "vamm.TorqueSensitivityConfig")
      .def("validate", &SensitivityCalibrationPlan::validate, "ValueError names the first bad field.");
  py::class_<SensitivityCalibrationResult>(sim, "SensitivityCalibrationResult")
      .def_readonly("sensitivity", &SensitivityCalibrationResult::sensitivity,
                    "k per joint, 1 if not fitted.")
      .def_readonly("load_torque", &SensitivityCalibrationResult::load_torque,
                    "Root sum of squares of the mass's torques per joint (N m).")
      .def_readonly("identified", &SensitivityCalibrationResult::identified, "Per joint.");
  sim.def("calibrate_torque_sensitivity", &vamm::sim::calibrate_torque_sensitivity, py::arg("simulation"),
          py::arg("plan") = SensitivityCalibrationPlan::gen3(),
          "Holds each pose of the plan and swings joint 1, without and with the mass, fits k, sets it on\n"
          "the simulation's estimator and returns it; ends with the mass off and the simulation reset\n"
          "to where it started (tare after it). ValueError for a bad plan or a refused fit.");
#else
  (void)m;
#endif
}

}  // namespace vamm::python
