#pragma once
// Shared helpers of the bind_<concept>.cpp files. Each of those defines
//   void vamm::python::bind_<concept>(pybind11::module_& m);
// and is picked up by bindings/CMakeLists.txt without further registration.
#include <pybind11/pybind11.h>

#include <string>
#include <tuple>

#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"
#include "vamm/status.hpp"

namespace vamm::python {

void bind_all(pybind11::module_& m);

// The Python door types (BasePath, DoorSequencer) hold up to 16 obstacles; C++ users pick their own.
constexpr int kPythonObstacles = 16;

// A pose from Python's (position, quaternion [w, x, y, z]).
inline Pose<double> make_pose(const Eigen::Vector3d& position, const Eigen::Vector4d& wxyz) {
  return Pose<double>{position, from_wxyz(wxyz)};
}

// A planner's answer for Python: (position, quaternion wxyz, twist [v; omega]), or ValueError naming
// the status it failed with.
using PoseTwist = std::tuple<Eigen::Vector3d, Eigen::Vector4d, Eigen::Matrix<double, 6, 1>>;
inline PoseTwist pose_twist(Status status, const Pose<double>& pose, const Twist<double>& twist) {
  if (status != Status::Ok) throw pybind11::value_error(std::string("vamm: ") + to_string(status));
  return {pose.position, to_wxyz(pose.orientation), twist};
}

}  // namespace vamm::python
