#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "vamm/quaternion.hpp"

namespace py = pybind11;

namespace vamm::python {

namespace {

using Quat = Quaternion<double>;
using Vec4 = Eigen::Vector4d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

Quat unit(const Vec4& wxyz) { return from_wxyz(wxyz); }

}  // namespace

void bind_quaternion(py::module_& m) {
  m.def(
      "quat_mul",
      [](const Vec4& q1, const Vec4& q2) -> Vec4 { return to_wxyz(quat_mul(unit(q1), unit(q2))); },
      py::arg("q1"), py::arg("q2"),
      "Quaternion product q1 (x) q2 (eq. 7), [w, x, y, z]; its rotation matrix is R1 R2.");
  m.def(
      "quat_inverse", [](const Vec4& q) -> Vec4 { return to_wxyz(quat_inverse(unit(q))); }, py::arg("q"),
      "Inverse quaternion (the conjugate {eta, -eps} for a unit quaternion), [w, x, y, z].");
  m.def(
      "quat_error",
      [](const Vec4& q_d, const Vec4& q) -> Vec3 { return orientation_error(unit(q_d), unit(q)); },
      py::arg("q_d"), py::arg("q"),
      "Orientation error e_O of eq. 8, the vector part of q_d (x) q^-1, shape (3,). The short way is\n"
      "taken: q and -q give the same error, and the rotation angle is at most pi.");
  m.def(
      "quat_error_quaternion",
      [](const Vec4& q_d, const Vec4& q) -> Vec4 { return to_wxyz(error_quaternion(unit(q_d), unit(q))); },
      py::arg("q_d"), py::arg("q"), "dQ = q_d (x) q^-1 with eta >= 0 (the short way), [w, x, y, z].");
  m.def(
      "quat_E", [](const Vec4& q) -> Mat3 { return quat_E(unit(q)); }, py::arg("q"),
      "E(eta, eps) = eta I - S(eps) of eq. 11 and 12, shape (3, 3).");
  m.def(
      "quat_rotational_stiffness",
      [](const Vec4& dq, const Mat3& k_o) -> Mat3 { return rotational_stiffness(unit(dq), k_o); },
      py::arg("dq"), py::arg("K_O"), "K'_O = 2 E^T(dQ) K_O of eq. 11, shape (3, 3).");
  m.def(
      "quat_rate", [](const Vec4& q, const Vec3& omega) -> Vec4 { return quat_rate(unit(q), omega); },
      py::arg("q"), py::arg("omega"),
      "Quaternion rate [eta', eps'] of eq. 12 under a world-axes angular velocity omega.");
  m.def(
      "quat_integrate",
      [](const Vec4& q, const Vec3& omega, double dt) -> Vec4 {
        return to_wxyz(integrate(unit(q), omega, dt));
      },
      py::arg("q"), py::arg("omega"), py::arg("dt"),
      "One step of eq. 12 with omega (world axes) held over dt, exact on the unit sphere: exp(omega dt) (x) "
      "q.");
  m.def(
      "quat_exp", [](const Vec3& v) -> Vec4 { return to_wxyz(quat_exp(v)); }, py::arg("rotation_vector"),
      "Unit quaternion of the rotation vector (angle |v| about v / |v|), [w, x, y, z].");
  m.def(
      "quat_log", [](const Vec4& q) -> Vec3 { return quat_log(unit(q)); }, py::arg("q"),
      "Rotation vector of a unit quaternion, short way (angle in [0, pi]).");
  m.def(
      "quat_from_euler_xyz",
      [](double a, double b, double c) -> Vec4 { return to_wxyz(from_euler_xyz(a, b, c)); }, py::arg("a"),
      py::arg("b"), py::arg("c"),
      "The paper's XYZ Euler angles (fixed axes x, then y, then z): R = Rz(c) Ry(b) Rx(a). [w, x, y, z].");
  m.def(
      "quat_to_rotation_matrix", [](const Vec4& q) -> Mat3 { return to_rotation_matrix(unit(q)); },
      py::arg("q"), "Rotation matrix of a quaternion [w, x, y, z] (normalized first).");
  m.def(
      "quat_from_rotation_matrix", [](const Mat3& r) -> Vec4 { return to_wxyz(from_rotation_matrix(r)); },
      py::arg("R"), "Unit quaternion [w, x, y, z] of a rotation matrix, with w >= 0.");
}

}  // namespace vamm::python
