#pragma once
// A rigid pose and the 6-vectors that act on it. Twists and wrenches are [linear; angular] in world
// axes; a wrench f_ext is the one the environment exerts on the robot at the tool point.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vamm {

template <typename S>
using Vector3 = Eigen::Matrix<S, 3, 1>;
template <typename S>
using Vector6 = Eigen::Matrix<S, 6, 1>;
template <typename S>
using Twist = Vector6<S>;
template <typename S>
using Wrench = Vector6<S>;

template <typename Scalar_>
struct Pose {
  using Scalar = Scalar_;
  Vector3<Scalar> position = Vector3<Scalar>::Zero();
  Eigen::Quaternion<Scalar> orientation = Eigen::Quaternion<Scalar>::Identity();

  static Pose identity() noexcept { return Pose{}; }
  bool is_finite() const noexcept { return position.allFinite() && orientation.coeffs().allFinite(); }
};

using Posed = Pose<double>;
using Twistd = Twist<double>;
using Wrenchd = Wrench<double>;

}  // namespace vamm
