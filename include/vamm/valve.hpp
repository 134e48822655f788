#pragma once
// A handwheel valve on a horizontal stem, as a valve-turning task needs it (beyond the paper, whose
// contact task is the door): where the gripper frame holding the rim is for any valve angle, and how
// fast it moves. Like the door, every number is a field that can be wrong: the planner works from
// estimated parameters and the admittance takes up the difference (eq. 7).
//
// Valve frame (as the simulation's valve model): origin at the hub, in the plane of the rim's
// centreline; s = (cos yaw, sin yaw, 0) the stem axis pointing out of the valve toward the robot; world
// up. A positive valve angle is a rotation about s, counter-clockwise as the robot sees the wheel: the
// opening direction of a standard valve ("righty-tighty"). The grasp point sits on the rim's centreline
// at grasp_angle about s from the top of the wheel. The gripper frame there has its z axis into the
// valve (-s), its x axis toward the hub (the fingers close across the rim, one inside it and one
// outside) and y = z x x along the rim; it turns rigidly with the wheel (the grasp holds the rim).
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vamm/error.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"

namespace vamm {

// Defaults: the simulation's default valve (a 250 mm handwheel of a DN50 gate valve, hub 1.05 m above
// the floor, 0.85 m ahead of a robot at the origin looking along +x).
template <typename Scalar_>
struct ValveParameters {
  using Scalar = Scalar_;
  Vector3<Scalar> hub_position = Vector3<Scalar>(Scalar(0.85), Scalar(0), Scalar(1.05));
  Scalar yaw = Scalar(3.141592653589793);  // s = (cos yaw, sin yaw, 0), out of the valve
  Scalar rim_radius = Scalar(0.125);       // hub to the rim's centreline
  Scalar grasp_angle = Scalar(0);          // grasp point about s from the top of the wheel

  Validation validate() const noexcept {
    if (!hub_position.allFinite()) return Validation::failure("hub_position", 0.0, "must be finite");
    if (!std::isfinite(yaw)) return Validation::failure("yaw", double(yaw), "must be finite");
    if (!detail::finite_positive(rim_radius))
      return Validation::failure("rim_radius", double(rim_radius), "must be > 0");
    if (!std::isfinite(grasp_angle))
      return Validation::failure("grasp_angle", double(grasp_angle), "must be finite");
    return Validation{};
  }
};

template <typename Scalar_>
class Valve {
 public:
  using Scalar = Scalar_;
  using Vector3 = vamm::Vector3<Scalar>;
  using Quaternion = Eigen::Quaternion<Scalar>;
  using Parameters = ValveParameters<Scalar>;

  explicit Valve(const Parameters& parameters = Parameters()) : parameters_(parameters) {
    validation_ = validate();
    require(validation_);
    stem_axis_ = Vector3(std::cos(parameters_.yaw), std::sin(parameters_.yaw), Scalar(0));
    const Quaternion to_grasp(Eigen::AngleAxis<Scalar>(parameters_.grasp_angle, stem_axis_));
    grasp_radial_ = to_grasp * Vector3::UnitZ();  // the top of the wheel turned to the grasp point
    Eigen::Matrix<Scalar, 3, 3> gripper;
    gripper.col(0) = -grasp_radial_;
    gripper.col(2) = -stem_axis_;
    gripper.col(1) = gripper.col(2).cross(gripper.col(0));
    grasp_orientation_closed_ = from_rotation_matrix(gripper);
  }

  Validation validate() const noexcept { return parameters_.validate(); }
  bool valid() const noexcept { return validation_.valid(); }
  const Parameters& parameters() const noexcept { return parameters_; }

  // The stem axis s (unit, horizontal, out of the valve): a positive rotation about it opens the valve.
  const Vector3& stem_axis() const noexcept { return stem_axis_; }
  const Vector3& hub_position() const noexcept { return parameters_.hub_position; }
  Scalar rim_radius() const noexcept { return parameters_.rim_radius; }

  Vector3 grasp_position(Scalar valve_angle) const noexcept {
    return parameters_.hub_position + turn(valve_angle) * (parameters_.rim_radius * grasp_radial_);
  }

  Quaternion grasp_orientation(Scalar valve_angle) const noexcept {
    return quat_mul(turn(valve_angle), grasp_orientation_closed_).normalized();
  }

  Pose<Scalar> grasp_pose(Scalar valve_angle) const noexcept {
    return Pose<Scalar>{grasp_position(valve_angle), grasp_orientation(valve_angle)};
  }

  // The twist [v; omega] (world axes) of the gripper frame on the rim while the wheel turns at
  // valve_rate: omega = theta' s, and the grasp point moves on its circle about the stem line.
  Twist<Scalar> grasp_twist(Scalar valve_angle, Scalar valve_rate) const noexcept {
    Twist<Scalar> twist;
    twist.template head<3>() =
        valve_rate * stem_axis_.cross(grasp_position(valve_angle) - parameters_.hub_position);
    twist.template tail<3>() = valve_rate * stem_axis_;
    return twist;
  }

  // The valve angle of a gripper frame held on the rim (the turn of its orientation about s from the
  // closed grasp frame, in (-pi, pi]): what the robot reads of the valve from its own tool pose.
  Scalar valve_angle_held(const Quaternion& grasp_orientation) const noexcept {
    Quaternion turned = quat_mul(grasp_orientation.normalized(), grasp_orientation_closed_.conjugate());
    if (turned.w() < Scalar(0)) turned.coeffs() = -turned.coeffs();  // the same rotation, |angle| <= pi
    return Scalar(2) * std::atan2(turned.vec().dot(stem_axis_), turned.w());
  }

 private:
  Quaternion turn(Scalar valve_angle) const noexcept {
    return Quaternion(Eigen::AngleAxis<Scalar>(valve_angle, stem_axis_));
  }

  Parameters parameters_;
  Validation validation_;
  Vector3 stem_axis_;
  Vector3 grasp_radial_;  // unit, hub to the grasp point at valve angle 0
  Quaternion grasp_orientation_closed_;
};

using ValveParametersd = ValveParameters<double>;
using Valved = Valve<double>;

}  // namespace vamm
