#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <limits>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "vamm/base.hpp"
#include "vamm/chain.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

template <typename Wmm_>
void update_or_throw(Wmm_& wmm, const Eigen::VectorXd& q) {
  if (q.size() != wmm.coordinates())
    throw Error("q has " + std::to_string(q.size()) + " entries, the mobile manipulator has " +
                std::to_string(wmm.coordinates()) + " coordinates [x, y, theta, q_m]");
  const Status status = wmm.update(q);
  if (!ok(status)) throw Error(std::string("q: ") + to_string(status));
}

// Base-task rows from Python: indices into q_b = [x, y, theta], two (x, y) or three, distinct.
template <int Rows_>
BaseTaskRows<Rows_> to_rows(const std::vector<int>& rows) {
  BaseTaskRows<Rows_> selection{};
  for (std::size_t r = 0; r < rows.size(); ++r) {
    if (rows[r] < 0 || rows[r] > 2)
      throw Error("rows: index " + std::to_string(rows[r]) + " is not one of 0, 1, 2");
    for (std::size_t s = 0; s < r; ++s)
      if (rows[s] == rows[r]) throw Error("rows: index " + std::to_string(rows[r]) + " repeated");
    selection.rows[r] = static_cast<std::uint8_t>(rows[r]);
  }
  return selection;
}

template <typename Wmm_>
Eigen::MatrixXd base_task_jacobian(Wmm_& wmm, const Eigen::VectorXd& q, const std::vector<int>& rows) {
  update_or_throw(wmm, q);
  Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(rows.size()), wmm.inputs());
  if (rows.size() == 2) {
    wmm.base_task_jacobian(to_rows<2>(rows), jacobian);
  } else if (rows.size() == 3) {
    wmm.base_task_jacobian(to_rows<3>(rows), jacobian);
  } else {
    throw Error("rows: " + std::to_string(rows.size()) + " base-task rows given, expected 2 or 3");
  }
  return jacobian;
}

template <typename Base_>
void bind_wmm(py::module_& m, const char* name) {
  using Wmm = MobileManipulator<Base_, ChainXd>;
  py::class_<Wmm>(m, name,
                  "Arm on a mobile base: q = [x, y, theta, q_m], v = [wheel speeds, arm joint speeds].\n"
                  "ee_jacobian is J = [J_qb G, J_m] (eq. 1), base_task_jacobian [G_b, 0] (eq. 3).")
      .def(py::init([](const Base_& base, const ChainXd& arm, const Eigen::Vector3d& mount_xyz,
                       double mount_yaw, double wheel_speed_limit) {
             return Wmm(base, arm, mount_from_xyz_yaw(mount_xyz.x(), mount_xyz.y(), mount_xyz.z(), mount_yaw),
                        wheel_speed_limit);
           }),
           py::arg("base"), py::arg("arm"), py::arg("mount_xyz") = Eigen::Vector3d::Zero(),
           py::arg("mount_yaw") = 0.0, py::arg("wheel_speed_limit") = std::numeric_limits<double>::infinity())
      .def_property_readonly("coordinates", &Wmm::coordinates)
      .def_property_readonly("inputs", &Wmm::inputs)
      .def_property_readonly("arm_joints", &Wmm::arm_joints)
      .def_property_readonly("base", &Wmm::base)
      .def_property_readonly("arm", &Wmm::arm)
      .def_property_readonly("mount", [](const Wmm& w) { return Eigen::Matrix4d(w.mount().matrix()); })
      .def_property_readonly("input_velocity_limits",
                             [](const Wmm& w) { return Eigen::VectorXd(w.input_velocity_limits()); })
      .def(
          "ee_pose",
          [](Wmm& w, const Eigen::VectorXd& q) {
            update_or_throw(w, q);
            return Eigen::Matrix4d(w.ee_pose().matrix());
          },
          py::arg("q"), "EE (tool point) pose in the world as a 4x4 matrix.")
      .def(
          "generalized_jacobian",
          [](Wmm& w, const Eigen::VectorXd& q) {
            update_or_throw(w, q);
            return Eigen::MatrixXd(w.generalized_jacobian());
          },
          py::arg("q"), "J_q of eq. 1 (6 x (3 + m)): EE twist per coordinate rate.")
      .def(
          "ee_jacobian",
          [](Wmm& w, const Eigen::VectorXd& q) {
            update_or_throw(w, q);
            return Eigen::MatrixXd(w.ee_jacobian());
          },
          py::arg("q"), "J = [J_qb G, J_m] of eq. 1 (6 x (b + m)): EE twist per input.")
      .def("base_task_jacobian", &base_task_jacobian<Wmm>, py::arg("q"),
           py::arg("rows") = std::vector<int>{0, 1},
           "[G_b, 0] of eq. 3 for the selected rows of q_b = [x, y, theta] (default x, y).")
      .def(
          "coordinate_rates",
          [](Wmm& w, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
            update_or_throw(w, q);
            if (v.size() != w.inputs())
              throw Error("v has " + std::to_string(v.size()) + " entries, expected " +
                          std::to_string(w.inputs()));
            return Eigen::VectorXd(w.coordinate_rates(v));
          },
          py::arg("q"), py::arg("v"), "q' = [G(q_b) v_b; v_m].");
}

}  // namespace

void bind_mobile_manipulator(py::module_& m) {
  bind_wmm<MecanumBased>(m, "MecanumManipulator");
  bind_wmm<DifferentialDriveBased>(m, "DifferentialDriveManipulator");
  bind_wmm<OmniBased>(m, "OmniManipulator");
  // One name for all bases: picks the class that matches the base model.
  const auto make = [](const auto& base, const ChainXd& arm, const Eigen::Vector3d& mount_xyz,
                       double mount_yaw, double wheel_speed_limit) {
    using Base = std::decay_t<decltype(base)>;
    return MobileManipulator<Base, ChainXd>(
        base, arm, mount_from_xyz_yaw(mount_xyz.x(), mount_xyz.y(), mount_xyz.z(), mount_yaw),
        wheel_speed_limit);
  };
  const double unlimited = std::numeric_limits<double>::infinity();
  const char* doc = "A mobile manipulator of the given base model and arm chain.";
  m.def(
      "MobileManipulator",
      [make](const MecanumBased& b, const ChainXd& a, const Eigen::Vector3d& xyz, double yaw, double limit) {
        return make(b, a, xyz, yaw, limit);
      },
      py::arg("base"), py::arg("arm"), py::arg("mount_xyz") = Eigen::Vector3d::Zero(),
      py::arg("mount_yaw") = 0.0, py::arg("wheel_speed_limit") = unlimited, doc);
  m.def(
      "MobileManipulator",
      [make](const DifferentialDriveBased& b, const ChainXd& a, const Eigen::Vector3d& xyz, double yaw,
             double limit) { return make(b, a, xyz, yaw, limit); },
      py::arg("base"), py::arg("arm"), py::arg("mount_xyz") = Eigen::Vector3d::Zero(),
      py::arg("mount_yaw") = 0.0, py::arg("wheel_speed_limit") = unlimited, doc);
  m.def(
      "MobileManipulator",
      [make](const OmniBased& b, const ChainXd& a, const Eigen::Vector3d& xyz, double yaw, double limit) {
        return make(b, a, xyz, yaw, limit);
      },
      py::arg("base"), py::arg("arm"), py::arg("mount_xyz") = Eigen::Vector3d::Zero(),
      py::arg("mount_yaw") = 0.0, py::arg("wheel_speed_limit") = unlimited, doc);
}

}  // namespace vamm::python
