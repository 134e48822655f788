// The MuJoCo harness as vamm._core._sim (the Python layer vamm.sim wraps it). Without MuJoCo the module
// still builds, without this part.
#include <pybind11/pybind11.h>

#include "bindings.hpp"

#ifdef VAMM_HAVE_SIM
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "vamm/controller.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/sim/runner.hpp"
#include "vamm/sim/simulation.hpp"

#include "trial_log.hpp"
#endif

namespace py = pybind11;

namespace vamm::python {

#ifdef VAMM_HAVE_SIM
namespace {

using namespace vamm::sim;
using Command = Eigen::Matrix<double, MecanumBase<double>::kInputs + kArmJoints, 1>;

std::tuple<Eigen::Vector3d, Eigen::Vector4d> pose_tuple(const Pose<double>& pose) {
  const Eigen::Quaterniond& q = pose.orientation;
  return {pose.position, Eigen::Vector4d(q.w(), q.x(), q.y(), q.z())};
}

void bind_options(py::module_& m) {
  py::class_<ModelErrors>(m, "ModelErrors", "Errors of the robot's own dynamic model (arm links and tool).")
      .def(py::init<>())
      .def(py::init([](double mass_fraction, double com_offset) {
             return ModelErrors{mass_fraction, com_offset};
           }),
           py::arg("mass_fraction"), py::arg("com_offset"))
      .def_readwrite("mass_fraction", &ModelErrors::mass_fraction, "Masses scaled by U[1 - f, 1 + f].")
      .def_readwrite("com_offset", &ModelErrors::com_offset, "Centres of mass moved by up to this (m).");

  py::class_<TorqueSensorNoise>(m, "TorqueSensorNoise", "Joint torques read: scaled, + bias + noise, delayed.")
      .def(py::init<>())
      .def_readwrite("noise_std", &TorqueSensorNoise::noise_std, "White noise per joint (N m).")
      .def_readwrite("bias_max", &TorqueSensorNoise::bias_max, "Bias drawn per trial in [-b, b] (N m).")
      .def_readwrite("scale_error_max", &TorqueSensorNoise::scale_error_max,
                     "Sensitivity error drawn per trial and joint in [-s, s], a fraction of the reading.")
      .def_readwrite("delay_cycles", &TorqueSensorNoise::delay_cycles, "Delay in control cycles.");

  py::enum_<AccelerationSource>(m, "AccelerationSource")
      .value("SIMULATOR", AccelerationSource::Simulator)
      .value("FINITE_DIFFERENCE", AccelerationSource::FiniteDifference);


  py::class_<SimulationOptions>(m, "SimulationOptions")
      .def(py::init<>())
      .def_static("ideal", &SimulationOptions::ideal,
                  "No model errors, no torque noise, bias or delay, MuJoCo's accelerations, no filter.")
      .def_readwrite("models_dir", &SimulationOptions::models_dir)
      .def_readwrite("seed", &SimulationOptions::seed)
      .def_readwrite("control_period", &SimulationOptions::control_period)
      .def_readwrite("model_errors", &SimulationOptions::model_errors)
      .def_readwrite("torque_noise", &SimulationOptions::torque_noise)
      .def_readwrite("acceleration", &SimulationOptions::acceleration)
      .def_readwrite("estimator", &SimulationOptions::estimator)
      .def_readwrite("bias_feedforward", &SimulationOptions::bias_feedforward);
}

void bind_scene(py::module_& m) {
  py::class_<BoxObstacle>(m, "BoxObstacle", "A box on the floor: centre (x, y), yaw, full side lengths (m).")
      .def(py::init([](double x, double y, double yaw, double length, double width, double height) {
             return BoxObstacle{x, y, yaw, length, width, height};
           }),
           py::arg("x") = 0.0, py::arg("y") = 0.0, py::arg("yaw") = 0.0, py::arg("length") = 0.3,
           py::arg("width") = 0.5, py::arg("height") = 0.25)
      .def_readwrite("x", &BoxObstacle::x)
      .def_readwrite("y", &BoxObstacle::y)
      .def_readwrite("yaw", &BoxObstacle::yaw)
      .def_readwrite("length", &BoxObstacle::length)
      .def_readwrite("width", &BoxObstacle::width)
      .def_readwrite("height", &BoxObstacle::height);

  py::class_<DoorPlacement>(m, "DoorPlacement", "Hinge axis at the floor (x, y) and the door frame's yaw.")
      .def(py::init([](double x, double y, double yaw) {
             return DoorPlacement{x, y, yaw};
           }),
           py::arg("x") = 2.2, py::arg("y") = 0.7, py::arg("yaw") = -1.5707963267948966)
      .def_readwrite("x", &DoorPlacement::x)
      .def_readwrite("y", &DoorPlacement::y)
      .def_readwrite("yaw", &DoorPlacement::yaw);

  py::class_<DoorDynamics>(m, "DoorDynamics",
                           "The door's resistance: closer -(closer_preload + closer_rate angle) [N m], "
                           "hinge damping [N m s/rad] and friction [N m], lever return spring "
                           "-(lever_preload + lever_rate angle) and damping; defaults are door.xml's.")
      .def(py::init<>())
      .def_static("without_closer", &DoorDynamics::without_closer)
      .def_readwrite("closer_preload", &DoorDynamics::closer_preload)
      .def_readwrite("closer_rate", &DoorDynamics::closer_rate)
      .def_readwrite("hinge_damping", &DoorDynamics::hinge_damping)
      .def_readwrite("hinge_friction", &DoorDynamics::hinge_friction)
      .def_readwrite("lever_preload", &DoorDynamics::lever_preload)
      .def_readwrite("lever_rate", &DoorDynamics::lever_rate)
      .def_readwrite("lever_damping", &DoorDynamics::lever_damping);

  py::class_<ValvePlacement>(m, "ValvePlacement",
                             "The floor point (x, y) below the valve's hub and the yaw of its stem axis "
                             "out of the valve.")
      .def(py::init([](double x, double y, double yaw) {
             return ValvePlacement{x, y, yaw};
           }),
           py::arg("x") = 0.85, py::arg("y") = 0.0, py::arg("yaw") = 3.141592653589793)
      .def_readwrite("x", &ValvePlacement::x)
      .def_readwrite("y", &ValvePlacement::y)
      .def_readwrite("yaw", &ValvePlacement::yaw);

  py::class_<ValveDynamics>(m, "ValveDynamics",
                            "The valve stem's running friction [N m] and viscous damping [N m s/rad]; "
                            "defaults are valve.xml's.")
      .def(py::init([](double friction, double damping) {
             return ValveDynamics{friction, damping};
           }),
           py::arg("friction") = 1.5, py::arg("damping") = 0.5)
      .def_readwrite("friction", &ValveDynamics::friction)
      .def_readwrite("damping", &ValveDynamics::damping);

  py::class_<SceneSpec>(m, "SceneSpec", "A scene: the WMM, the door or the valve (not both), box obstacles.")
      .def(py::init<>())
      .def_static("door_opening", &SceneSpec::door_opening)
      .def_static("hand_guiding", &SceneSpec::hand_guiding)
      .def_static("valve_turning", &SceneSpec::valve_turning)
      .def_readwrite("door", &SceneSpec::door)
      .def_readwrite("door_placement", &SceneSpec::door_placement)
      .def_readwrite("door_dynamics", &SceneSpec::door_dynamics)
      .def_readwrite("valve", &SceneSpec::valve)
      .def_readwrite("valve_placement", &SceneSpec::valve_placement)
      .def_readwrite("valve_dynamics", &SceneSpec::valve_dynamics)
      .def_readwrite("obstacles", &SceneSpec::obstacles);

  m.def("compose_scene_xml", &compose_scene_xml, py::arg("spec"), "Top-level MJCF text of a scene.");
  m.def("default_models_dir", &default_models_dir);
}

void bind_operator(py::module_& m) {
  py::class_<OperatorParameters>(m, "OperatorParameters",
                                 "A hand on the tool: spring-damper to a moving anchor.")
      .def(py::init<>())
      .def_readwrite("stiffness", &OperatorParameters::stiffness)
      .def_readwrite("damping", &OperatorParameters::damping)
      .def_readwrite("rotational_stiffness", &OperatorParameters::rotational_stiffness)
      .def_readwrite("rotational_damping", &OperatorParameters::rotational_damping)
      .def_readwrite("displacement", &OperatorParameters::displacement)
      .def_readwrite("start_time", &OperatorParameters::start_time)
      .def_readwrite("duration", &OperatorParameters::duration)
      .def_readwrite("release_time", &OperatorParameters::release_time);

  py::class_<OperatorVariation>(m, "OperatorVariation", "Relative trial-to-trial spread of the parameters.")
      .def(py::init<>())
      .def_readwrite("stiffness", &OperatorVariation::stiffness)
      .def_readwrite("damping", &OperatorVariation::damping)
      .def_readwrite("displacement", &OperatorVariation::displacement)
      .def_readwrite("duration", &OperatorVariation::duration)
      .def_readwrite("timing", &OperatorVariation::timing);

  m.def(
      "sample_operator",
      [](const OperatorParameters& nominal, const OperatorVariation& variation, std::uint64_t seed) {
        std::mt19937_64 random(seed);
        return sample_operator(nominal, variation, random);
      },
      py::arg("nominal"), py::arg("variation"), py::arg("seed"),
      "One trial's operator, drawn from the seed.");
}

void bind_measurement(py::module_& m) {
  py::class_<Measurement>(m, "Measurement", "Everything measured at one instant (see simulation.hpp).")
      .def_readonly("time", &Measurement::time)
      .def_readonly("q", &Measurement::q)
      .def_readonly("qd", &Measurement::qd)
      .def_readonly("tau_true", &Measurement::tau_true)
      .def_readonly("tau_sensor", &Measurement::tau_sensor)
      .def_readonly("tau_model", &Measurement::tau_model)
      .def_readonly("jacobian", &Measurement::jacobian)
      .def_readonly("sensor_wrench", &Measurement::sensor_wrench)
      .def_readonly("applied_wrench", &Measurement::applied_wrench)
      .def_readonly("contact_wrench", &Measurement::contact_wrench)
      .def_readonly("grasp_wrench", &Measurement::grasp_wrench)
      .def_readonly("true_wrench", &Measurement::true_wrench)
      .def_readonly("estimated_wrench", &Measurement::estimated_wrench)
      .def_readonly("estimated_raw", &Measurement::estimated_raw)
      .def_readonly("torque_residual", &Measurement::torque_residual,
                    "tau_model - tau_sensor / k (k: the estimator's sensitivity), before its offset:\n"
                    "what a tare averages.")
      .def_readonly("estimator_status", &Measurement::estimator_status);

  py::class_<WmmGeometry>(m, "WmmGeometry")
      .def_readonly("wheel_radius", &WmmGeometry::wheel_radius)
      .def_readonly("half_length", &WmmGeometry::half_length)
      .def_readonly("half_width", &WmmGeometry::half_width)
      .def_readonly("mount_position", &WmmGeometry::mount_position)
      .def_readonly("mount_yaw", &WmmGeometry::mount_yaw)
      .def_readonly("tool_length", &WmmGeometry::tool_length);
}

void bind_simulation(py::module_& m) {
  py::class_<Simulation>(m, "Simulation", "The WMM in a MuJoCo 2.2 scene, stepped at its control rate.")
      .def(py::init<const SceneSpec&, const SimulationOptions&>(), py::arg("scene"), py::arg("options"))
      .def(py::init<const std::string&, const SimulationOptions&>(), py::arg("path"), py::arg("options"))
      .def_static("paper_q0", &Simulation::paper_q0)
      .def("reset", py::overload_cast<>(&Simulation::reset))
      .def("reset", py::overload_cast<const Coordinates&>(&Simulation::reset), py::arg("q"))
      .def("reset_keyframe", &Simulation::reset_keyframe, py::arg("name"))
      .def("randomize", &Simulation::randomize, py::arg("seed"))
      .def("set_torque_offset", &Simulation::set_torque_offset, py::arg("offset"),
           "Joint-space tare of the wrench estimate (7,), typically the mean of tau_model - tau_sensor\n"
           "at rest with nothing touching the tool. NaN/Inf: Status.NonFiniteInput, offset kept.")
      .def_property_readonly("torque_offset", &Simulation::torque_offset)
      .def("set_torque_sensitivity", &Simulation::set_torque_sensitivity, py::arg("sensitivity"),
           "Sensitivities (7,) the estimator divides out of the readings (calibrate_torque_sensitivity);\n"
           "reset() keeps them, randomize() sets them to 1. ValueError names a bad value; tare after it.")
      .def_property_readonly("torque_sensitivity", &Simulation::torque_sensitivity)
      .def_property_readonly("drawn_torque_sensitivity", &Simulation::drawn_torque_sensitivity,
                             "Ground truth: the sensors' sensitivities drawn for this trial.")
      .def("set_base_rates", &Simulation::set_base_rates, py::arg("rates"),
           "Base servo targets [x', y', theta'] (world). NaN/Inf: returns Status.NonFiniteInput, target zero.")
      .def("set_arm_velocities", &Simulation::set_arm_velocities, py::arg("velocities"),
           "Arm joint velocity targets. NaN/Inf: returns Status.NonFiniteInput, targets zero.")
      .def(
          "command", [](Simulation& sim, const Command& v) { return sim.command(sim.mecanum_base(), v); },
          py::arg("v"),
          "v = [4 wheel speeds (rad/s); 7 arm joint velocities], through the scene's mecanum G(q_b).\n"
          "NaN/Inf: returns Status.NonFiniteInput and holds base and arm still.")
      .def("step", &Simulation::step)
      .def("mecanum_base", &Simulation::mecanum_base)
      .def_property_readonly("time", &Simulation::time)
      .def_property_readonly("control_period", &Simulation::control_period)
      .def_property_readonly("q", &Simulation::q)
      .def_property_readonly("qd", &Simulation::qd)
      .def_property_readonly("base_pose", &Simulation::base_pose)
      .def_property_readonly("base_rates", &Simulation::base_rates)
      .def_property_readonly("base_forces", &Simulation::base_forces)
      .def_property_readonly("arm_positions", &Simulation::arm_positions)
      .def_property_readonly("arm_velocities", &Simulation::arm_velocities)
      .def_property_readonly("arm_torques", &Simulation::arm_torques)
      .def_property_readonly(
          "tool_pose", [](const Simulation& sim) { return pose_tuple(sim.tool_pose()); },
          "(position, quaternion [w, x, y, z]) of the tool point, world frame.")
      .def_property_readonly("tool_twist", &Simulation::tool_twist)
      .def_property_readonly("arm_jacobian", &Simulation::arm_jacobian)
      .def_property_readonly("measurement", &Simulation::measurement, py::return_value_policy::copy)
      .def("apply_tool_wrench", &Simulation::apply_tool_wrench, py::arg("wrench"),
           "External wrench on the robot at the tool point (world). NaN/Inf: returns\n"
           "Status.NonFiniteInput and the previous wrench stays applied.")
      .def("set_tool_load", &Simulation::set_tool_load, py::arg("mass"), py::arg("offset"),
           "Hangs a point mass (kg) centred offset (3,) from the tool point, tool frame, on the tool\n"
           "(mass 0 takes it off; so does reset()). The robot's model does not have it, nor does\n"
           "Measurement.true_wrench. ValueError for a mass < 0 or a value that is not finite.")
      .def_property_readonly("tool_load_mass", &Simulation::tool_load_mass)
      .def(
          "attach_operator",
          [](Simulation& sim, const OperatorParameters& p) { sim.attach_operator(Operator(p)); },
          py::arg("parameters"), "The operator's hand closes on the tool where it is now.")
      .def("detach_operator", &Simulation::detach_operator)
      .def_property_readonly("has_door", &Simulation::has_door)
      .def_property_readonly("door_angle", &Simulation::door_angle)
      .def_property_readonly("lever_angle", &Simulation::lever_angle)
      .def_property_readonly("latched", &Simulation::latched)
      .def_property_readonly("has_valve", &Simulation::has_valve)
      .def_property_readonly("valve_angle", &Simulation::valve_angle,
                             "rad, positive opens; 0 without a valve")
      .def_property_readonly("has_grasp", &Simulation::has_grasp,
                             "the scene has a grasp weld (door lever or valve rim)")
      .def_property_readonly("grasped", &Simulation::grasped)
      .def_property_readonly("grasp_distance", &Simulation::grasp_distance)
      .def_property_readonly("grasp_angle", &Simulation::grasp_angle)
      .def_property_readonly("grasp_rotation", &Simulation::grasp_rotation,
                             "the tool frame's turn from the grasp frame, a rotation vector in its axes "
                             "(x closing, y bar, z approach); try_grasp bounds each component")
      .def("try_grasp", &Simulation::try_grasp)
      .def("release_grasp", &Simulation::release_grasp)
      .def("set_auto_grasp", &Simulation::set_auto_grasp, py::arg("enabled"))
      .def_property("grip_closing_time", &Simulation::grip_closing_time, &Simulation::set_grip_closing_time,
                    "Seconds over which the grip builds to full strength after the weld engages (0: at once); "
                    "a negative or non-finite value raises SimulationError.")
      .def_property_readonly("grip_strength", &Simulation::grip_strength,
                             "The grip's strength in [0, 1] (minimum-jerk over the closing time); 0 when not grasped.")
      .def_property("grip_holding_force", &Simulation::grip_holding_force,
                    &Simulation::set_grip_holding_force,
                    "N: the largest weld force the grip holds (times its strength) before it slips; the "
                    "scene's vamm_grip_holding_force, inf without it. Not > 0 raises SimulationError.")
      .def_property_readonly("grasp_slipped", &Simulation::grasp_slipped,
                             "The grasp slipped (its weld force exceeded the holding force); it stays open "
                             "until reset.")
      .def_property_readonly("base_obstacle_clearance", &Simulation::base_obstacle_clearance)
      .def_property_readonly("geometry", &Simulation::geometry)
      .def_property_readonly("timestep", [](const Simulation& sim) { return sim.physics().timestep(); })
      .def_property_readonly("source", [](const Simulation& sim) { return sim.physics().source(); });
}

using Wmm = MobileManipulator<MecanumBase<double>, Chain<double, 7>>;
using trial_log::RowMatrix;

// The controller's model of the scene's robot: its mecanum base, the Gen3 chain, the mount of wmm.xml.
Wmm model_of(const Simulation& sim) {
  const WmmGeometry& g = sim.geometry();
  return Wmm(
      sim.mecanum_base(), gen3_chain<double>(g.tool_length),
      mount_from_xyz_yaw(g.mount_position.x(), g.mount_position.y(), g.mount_position.z(), g.mount_yaw));
}

template <typename Law_>
TrialLog run_with(Simulation& sim, const Eigen::Ref<const RowMatrix>& ee_pose,
                  const Eigen::Ref<const RowMatrix>& ee_twist, const Eigen::Ref<const RowMatrix>& base,
                  const Eigen::Ref<const RowMatrix>& base_rate, const RunnerOptions& options) {
  Wmm wmm = model_of(sim);
  if (!ok(wmm.update(sim.q()))) throw SimulationError("the controller's model rejects the scene's q");
  using Controller = vamm::Controller<Wmm, Law_, 2>;
  Controller controller(wmm, typename Controller::Config{});
  controller.reset(sim.tool_pose());
  const double start = sim.time();
  const double dt = sim.control_period();
  const Eigen::Index last = ee_pose.rows() - 1;
  auto reference = [&](double t, const Simulation&) {
    const Eigen::Index k =
        std::min<Eigen::Index>(last, static_cast<Eigen::Index>(std::lround((t - start) / dt)));
    TrialReference target;
    target.ee.position = ee_pose.row(k).head<3>().transpose();
    target.ee.orientation =
        Eigen::Quaterniond(ee_pose(k, 3), ee_pose(k, 4), ee_pose(k, 5), ee_pose(k, 6)).normalized();
    target.ee_twist = ee_twist.row(k).transpose();
    target.base = base.row(k).transpose();
    target.base_rate = base_rate.row(k).transpose();
    return target;
  };
  return run_trial(sim, controller, reference, options);
}

py::dict run_trial_py(Simulation& sim, const std::string& law, const Eigen::Ref<const RowMatrix>& ee_pose,
                      const Eigen::Ref<const RowMatrix>& ee_twist, const Eigen::Ref<const RowMatrix>& base,
                      const Eigen::Ref<const RowMatrix>& base_rate, bool use_true_wrench, bool auto_grasp) {
  const Eigen::Index n = ee_pose.rows();
  if (n == 0 || ee_pose.cols() != 7 || ee_twist.cols() != 6 || base.cols() != 2 || base_rate.cols() != 2 ||
      ee_twist.rows() != n || base.rows() != n || base_rate.rows() != n)
    throw std::invalid_argument(
        "vamm: run_trial needs N > 0 rows of ee_pose (N, 7) [x y z w qx qy qz], ee_twist (N, 6), base (N, "
        "2), "
        "base_rate (N, 2), one row per control period");
  RunnerOptions options;
  options.duration = static_cast<double>(n) * sim.control_period();
  options.use_true_wrench = use_true_wrench;
  options.auto_grasp = auto_grasp;
  TrialLog log;
  if (law == "fixed")
    log = run_with<FixedGains<double>>(sim, ee_pose, ee_twist, base, base_rate, options);
  else if (law == "variable")
    log = run_with<VariableGains<double>>(sim, ee_pose, ee_twist, base, base_rate, options);
  else if (law == "tank")
    log = run_with<EnergyTankGains<double>>(sim, ee_pose, ee_twist, base, base_rate, options);
  else
    throw std::invalid_argument("vamm: gain law must be 'fixed', 'variable' or 'tank', not '" + law + "'");
  return trial_log::to_dict(log);
}

}  // namespace
#endif

void bind_sim(py::module_& m) {
#ifdef VAMM_HAVE_SIM
  py::module_ sim = m.def_submodule("_sim", "MuJoCo 2.2 harness (use the Python package vamm.sim).");
  // A bad scene or option is a configuration error like the library's own (ValueError); divergence is
  // a failure of the run (RuntimeError).
  py::register_exception<vamm::sim::SimulationError>(sim, "SimulationError", PyExc_ValueError);
  py::register_exception<vamm::sim::DivergenceError>(sim, "DivergenceError", PyExc_RuntimeError);
  // The estimator's configuration is the library's own (vamm.WrenchEstimatorConfig), named here too.
  sim.attr("WrenchEstimatorConfig") = m.attr("WrenchEstimatorConfig");
  bind_options(sim);
  bind_scene(sim);
  bind_operator(sim);
  bind_measurement(sim);
  bind_simulation(sim);
  sim.def(
      "run_trial", &run_trial_py, py::arg("simulation"), py::arg("law"), py::arg("ee_pose"),
      py::arg("ee_twist"), py::arg("base"), py::arg("base_rate"), py::arg("use_true_wrench") = false,
      py::arg("auto_grasp") = false,
      "One closed-loop trial of the library's controller (paper defaults, base rows x, y) with the gain law\n"
      "'fixed', 'variable' or 'tank', following one reference row per control period, all in C++.\n"
      "Returns the log as a dict of numpy arrays (one row per cycle).");
#else
  (void)m;
#endif
}

}  // namespace vamm::python
