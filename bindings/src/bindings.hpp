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

// A planner's fixed pose (e.g. DoorTrajectory::grasp_pose) as Python's (position, wxyz, zero twist).
template <typename Planner_, typename Method_>
auto fixed_pose(Method_ method) {
  return [method](const Planner_& planner) {
    return pose_twist(Status::Ok, (planner.*method)(), Twist<double>::Zero());
  };
}

// A planner's method elapsed -> (pose, twist) -> Status, e.g. DoorTrajectory::insertion, as Python's
// planner.method(elapsed) -> (position, wxyz, twist).
template <typename Planner_, typename Method_>
auto planned_pose(Method_ method) {
  return [method](const Planner_& planner, double elapsed) {
    Pose<double> pose;
    Twist<double> twist;
    const Status status = (planner.*method)(elapsed, pose, twist);
    return pose_twist(status, pose, twist);
  };
}

}  // namespace vamm::python
