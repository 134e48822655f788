// The C++ door trial (vamm/sim/door_trial.hpp) as vamm.sim.run_door_trial: the whole Sec. 4.3 task,
// sequencer, perception, tare, controller and physics, in one call without Python in the loop. Python
// fills DoorTrialConfig from the experiment's configuration (see tests/python/test_door_trial.py).
// Registered in the harness's submodule, after bind_sim; without MuJoCo there is nothing to bind.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

#ifdef VAMM_HAVE_SIM
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "trial_log.hpp"
#include "vamm/sim/door_trial.hpp"
#endif

namespace py = pybind11;

namespace vamm::python {

#ifdef VAMM_HAVE_SIM
namespace {

using namespace vamm::sim;

// The runner's log under the same keys as vamm.sim.run_trial returns it, and the door's outcome.
py::dict result_to_dict(const DoorTrialResult& result) {
  py::dict d = trial_log::to_dict(result.log);
  // Phases as the Python trial numbers them: the index of the letter in "-ABCDE" (0: none).
  std::vector<int> phase;
  for (DoorPhase p : result.phase) {
    const char letter = phase_letter(p);
    phase.push_back(letter == '-' ? 0 : 1 + (letter - 'A'));
  }
  d["phase"] = trial_log::column(phase);
  const std::vector<int> settled(result.lever_settled.begin(), result.lever_settled.end());
  d["lever_settled"] = trial_log::column(settled);
  d["planned_path"] = trial_log::stack(result.planned_path);
  d["torque_offset"] = result.torque_offset;
  d["grasped_seen"] = result.grasped;
  d["grasp_slipped"] = result.grasp_slipped;
  d["grasp_attempts"] = result.grasp_attempts;
  d["latch_released"] = result.latch_released;
  d["final_phase"] = result.final_phase;
  d["max_door_angle"] = result.max_door_angle();
  d["min_clearance"] = result.min_clearance();
  d["success"] = result.success();
  d["replanned"] = result.replanned;
  d["replan_door_angle"] = result.replan_door_angle;
  return d;
}

void bind_config(py::module_& sim) {
  py::enum_<DoorTrialLaw>(sim, "DoorTrialLaw", "The controller's gain law, with the paper's presets.")
      .value("FIXED", DoorTrialLaw::Fixed)
      .value("VARIABLE", DoorTrialLaw::Variable)
      .value("TANK", DoorTrialLaw::Tank);

  using C = DoorTrialConfig;
  py::class_<C>(sim, "DoorTrialConfig",
                "What the robot knows in a door trial: the door as estimated, the handle as seen\n"
                "(perception_offset = observed bar - planned grasp point), its map of the boxes, the\n"
                "sequencer's parameters; and the trial's control settings.")
      .def(py::init<>())
      .def_static(
          "paper", &C::paper,
          "The door experiment's defaults: plan 3 cm / -2 cm off, 40 deg swing, the base stopping\n"
          "0.175 m toward the hinge, both tares, scenario 1's box at (0.7, -0.35) mapped exactly, the\n"
          "handle seen exactly, the Gen3's stops kept (2 rad/s^2, 0.1 rad margin). Run it in\n"
          "door_trial_scene((0.7, -0.35), 0.3): the plain 'door' scene\n"
          "has its box elsewhere (x 0.95), in the base's path.")
      .def_readwrite("planned_door", &C::planned_door, "vamm.DoorParameters of the estimated door")
      .def_readwrite("perception_offset", &C::perception_offset,
                     "observed bar - planned grasp point (3,) [m]")
      .def_readwrite("later_perception_offsets", &C::later_perception_offsets,
                     "the handle as seen again before grasp attempts 2, 3, ... (list of (3,)) [m]")
      .def_readwrite("mapped_obstacles", &C::mapped_obstacles, "list of vamm.GroundBox (the robot's map)")
      .def_readwrite("sequencer", &C::sequencer, "vamm.DoorSequencerParameters")
      .def_readwrite("law", &C::law)
      .def_readwrite("ee_tracking_gain", &C::ee_tracking_gain)
      .def_readwrite("base_tracking_gain", &C::base_tracking_gain)
      .def_readwrite("arm_conditioning", &C::arm_conditioning, "vamm.ArmConditioning (off by default)")
      .def_readwrite("joint_limits", &C::joint_limits,
                     "vamm.JointPositionLimits: the Gen3's stops as velocity bounds\n"
                     "(off by default, on in paper())")
      .def_readwrite("limit_handling", &C::limit_handling,
                     "vamm.LimitHandling of the velocity bounds (SCALE by default)")
      .def_readwrite("wheel_rim_speed_limit", &C::wheel_rim_speed_limit, "m/s")
      .def_readwrite("base_hinge_offset", &C::base_hinge_offset,
                     "the base's stop shifted this far toward the hinge side (m)")
      .def_readwrite("grasp_in_phase_c", &C::grasp_in_phase_c,
                     "close the gripper in C at rest (True) or on capture tolerance (False, auto grasp)")
      .def_readwrite("tare_duration", &C::tare_duration, "s at rest before the insertion (and at the start)")
      .def_readwrite("tare_at_start", &C::tare_at_start,
                     "also tare over the trial's first tare_duration, at the start pose")
      .def_readwrite("duration_limit", &C::duration_limit, "s")
      .def_readwrite("success_door_angle", &C::success_door_angle, "rad")
      .def_readwrite("start", &C::start, "q at the start [x, y, theta, q1..q7]")
      .def_readwrite("replan_swing", &C::replan_swing,
                     "re-plan E's swing online about the hinge fitted to the held tool (vamm.SwingReplanner)")
      .def_readwrite("replan", &C::replan, "vamm.SwingReplannerConfig of that re-plan")
      .def(
          "validate", [](const C& c) { vamm::sim::detail::require_door_trial(c.validate()); },
          "Raises ValueError naming the first bad field.");

  sim.def("door_trial_scene", &door_trial_scene, py::arg("box_center"), py::arg("box_size") = 0.3,
          py::arg("box_height") = 0.25, "The door scene with one (true) box on the floor.");
}

}  // namespace
#endif

void bind_door_trial(py::module_& m) {
#ifdef VAMM_HAVE_SIM
  py::module_ sim = m.attr("_sim").cast<py::module_>();
  bind_config(sim);
  sim.def(
      "run_door_trial",
      [](Simulation& simulation, const DoorTrialConfig& config) {
        DoorTrialResult result;
        {
          py::gil_scoped_release release;
          result = run_door_trial(simulation, config);
        }
        return result_to_dict(result);
      },
      py::arg("simulation"), py::arg("config"),
      "One door trial (Sec. 4.3, phases A-E) all in C++: resets the simulation to config.start, runs\n"
      "until the sequencer ends it or duration_limit passes. Returns run_trial's log as numpy arrays\n"
      "plus phase (index in '-ABCDE'), lever_settled (1/0), planned_path, torque_offset, grasped_seen,\n"
      "grasp_slipped, grasp_attempts, latch_released, final_phase, max_door_angle, min_clearance,\n"
      "success (Table 5's criteria), replanned and replan_door_angle (rad; NaN without a re-plan).");
#else
  (void)m;
#endif
}

}  // namespace vamm::python
