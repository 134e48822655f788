// vamm.ValveParameters, vamm.Valve, vamm.ValveTrajectory: a handwheel valve's grasp frame and the
// valve-turning reference (valve.hpp, valve_trajectory.hpp).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <tuple>

#include "bindings.hpp"
#include "vamm/valve_trajectory.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;

void bind_valve_model(py::module_& m) {
  using P = ValveParameters<double>;
  py::class_<P>(m, "ValveParameters",
                "A handwheel valve on a horizontal stem (defaults: the simulation's default valve). Valve\n"
                "frame: hub on the rim's plane, stem axis s = (cos yaw, sin yaw, 0) out of the valve; a\n"
                "positive valve angle (about s) opens it. Lengths in m, angles in rad.")
      .def(py::init<>())
      .def_readwrite("hub_position", &P::hub_position, "the hub, on the plane of the rim's centreline, (3,)")
      .def_readwrite("yaw", &P::yaw, "heading of the stem axis out of the valve")
      .def_readwrite("rim_radius", &P::rim_radius, "hub to the rim's centreline")
      .def_readwrite("grasp_angle", &P::grasp_angle, "grasp point about s from the top of the wheel");

  using V = Valve<double>;
  py::class_<V>(m, "Valve",
                "Grasp frame of a gripper holding the rim for any valve angle. Tool z into the valve (-s),\n"
                "tool x toward the hub; quaternions [w, x, y, z].")
      .def(py::init<const P&>(), py::arg("parameters") = P(), "Validates (ValueError names a bad field).")
      .def_property_readonly("parameters", &V::parameters)
      .def_property_readonly("stem_axis", [](const V& v) -> Vec3 { return v.stem_axis(); })
      .def_property_readonly("hub_position", [](const V& v) -> Vec3 { return v.hub_position(); })
      .def_property_readonly("rim_radius", &V::rim_radius)
      .def("grasp_position", &V::grasp_position, py::arg("valve_angle"))
      .def(
          "grasp_orientation",
          [](const V& v, double angle) -> Vec4 { return to_wxyz(v.grasp_orientation(angle)); },
          py::arg("valve_angle"))
      .def(
          "grasp_pose",
          [](const V& v, double angle) {
            const Pose<double> p = v.grasp_pose(angle);
            return std::make_tuple(p.position, to_wxyz(p.orientation));
          },
          py::arg("valve_angle"), "(position, quaternion wxyz)")
      .def("grasp_twist", &V::grasp_twist, py::arg("valve_angle"), py::arg("valve_rate"),
           "[v; omega] of the held grasp frame, world axes")
      .def(
          "valve_angle_held",
          [](const V& v, const Vec4& wxyz) { return v.valve_angle_held(from_wxyz(wxyz)); },
          py::arg("grasp_orientation"), "The valve angle (-pi, pi] of a gripper frame that holds the rim.");
}

void bind_valve_trajectory(py::module_& m) {
  using P = ValveTrajectoryParameters<double>;
  py::class_<P>(m, "ValveTrajectoryParameters", "Timing and target of the valve turn [m, s, rad].")
      .def(py::init<>())
      .def_readwrite("pregrasp_distance", &P::pregrasp_distance, "pre-grasp pose out along s")
      .def_readwrite("insert_duration", &P::insert_duration)
      .def_readwrite("turn_angle", &P::turn_angle, "in [-pi, pi], not 0; positive opens")
      .def_readwrite("turn_duration", &P::turn_duration);

  using T = ValveTrajectory<double>;
  py::class_<T>(m, "ValveTrajectory",
                "EE references from valve parameters: insertion onto the rim along the stem, then the turn\n"
                "about it. Each call returns (position, quaternion wxyz, twist [v; omega]).")
      .def(py::init<const Valve<double>&, const P&>(), py::arg("valve"), py::arg("parameters") = P())
      .def_property_readonly("valve", &T::valve)
      .def_property_readonly("parameters", &T::parameters)
      .def("grasp_pose", fixed_pose<T>(&T::grasp_pose))
      .def("pregrasp_pose", fixed_pose<T>(&T::pregrasp_pose))
      .def("insertion", planned_pose<T>(&T::insertion), py::arg("elapsed"))
      .def("turn", planned_pose<T>(&T::turn), py::arg("turn_elapsed"))
      .def(
          "turn_profile",
          [](const T& t, double elapsed) {
            const auto profile = t.turn_profile(elapsed);
            return std::make_tuple(profile.progress, profile.rate);
          },
          py::arg("turn_elapsed"), "(valve angle, rate)")
      .def_property_readonly("total_duration", &T::total_duration);
}

}  // namespace

void bind_valve(py::module_& m) {
  bind_valve_model(m);
  bind_valve_trajectory(m);
}

}  // namespace vamm::python
