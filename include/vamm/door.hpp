#pragma once
// A hinged door with a lever handle, as the door-opening task (Sec. 4.3) needs it: where the grasp
// point and the gripper frame are for any lever angle and door angle, and how fast they move. The
// planner works from estimated parameters, so every number is a field that can be wrong.
//
// Door frame (as the simulation's door model): origin where the hinge axis meets the floor, u along
// the closed panel from the hinge to the free edge, n the push direction (normal of the panel pointing
// away from the robot), world up. The hinge side (left or right as seen from the pushing side) fixes
// n = +-(up x u); the door opens by a positive rotation about a = u x n (= +-up), which takes u toward n.
// The lever turns about an axis normal to the panel through the lever axis point; its arm points from
// there toward the hinge, and a positive lever angle presses the handle down, i.e. it is a rotation
// about b = u x up. The gripper frame at the grasp point has its z axis into the door (n) and its x
// axis down, and turns rigidly with the lever and the panel (the grasp holds the bar).
#include <cmath>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vamm/error.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"

namespace vamm {

enum class HingeSide : std::uint8_t { Left, Right };

// Defaults: the simulation's default door (an ordinary interior door; lever throw and latch release
// from BHMA typical values).
template <typename Scalar_>
struct DoorParameters {
  using Scalar = Scalar_;
  Vector3<Scalar> hinge_position = Vector3<Scalar>(Scalar(2.2), Scalar(0.7), Scalar(0));  // hinge at floor
  Scalar yaw = Scalar(-1.5707963267948966);  // u = (cos yaw, sin yaw, 0)
  HingeSide hinge_side = HingeSide::Left;
  Scalar panel_width = Scalar(0.9);
  Scalar lever_axis_distance = Scalar(0.8);           // from the hinge axis, along u
  Scalar lever_height = Scalar(1.0);                  // above the hinge's floor point
  Scalar handle_standoff = Scalar(0.10);              // grasp point in front of the hinge axis (toward -n)
  Scalar grasp_radius = Scalar(0.1);                  // grasp point from the lever axis, toward the hinge
  Scalar lever_throw = Scalar(0.7853981633974483);    // 45 deg: the lever's stop
  Scalar latch_release = Scalar(0.6108652381980153);  // 35 deg: the latch lets go past this
  Scalar opening_limit = Scalar(1.7453292519943295);  // 100 deg: the door stop

  Validation validate() const noexcept {
    if (!hinge_position.allFinite()) return Validation::failure("hinge_position", 0.0, "must be finite");
    if (!std::isfinite(yaw)) return Validation::failure("yaw", double(yaw), "must be finite");
    if (!detail::finite_positive(panel_width))
      return Validation::failure("panel_width", double(panel_width), "must be > 0");
    if (!detail::finite_positive(grasp_radius))
      return Validation::failure("grasp_radius", double(grasp_radius), "must be > 0");
    // The lever arm points toward the hinge: its grasp point must stay on the panel's side of the axis.
    if (!(lever_axis_distance > grasp_radius) || !(lever_axis_distance <= panel_width))
      return Validation::failure("lever_axis_distance", double(lever_axis_distance),
                                 "must lie in (grasp_radius, panel_width]");
    if (!(lever_height > grasp_radius) || !std::isfinite(lever_height))
      return Validation::failure("lever_height", double(lever_height), "must exceed grasp_radius");
    if (!(handle_standoff >= Scalar(0)) || !std::isfinite(handle_standoff))
      return Validation::failure("handle_standoff", double(handle_standoff), "must be finite and >= 0");
    if (!detail::finite_positive(lever_throw) || !(lever_throw <= Scalar(kHalfPi)))
      return Validation::failure("lever_throw", double(lever_throw), "must lie in (0, pi/2]");
    if (!detail::finite_positive(latch_release) || !(latch_release <= lever_throw))
      return Validation::failure("latch_release", double(latch_release), "must lie in (0, lever_throw]");
    if (!detail::finite_positive(opening_limit) || !(opening_limit <= Scalar(kPi)))
      return Validation::failure("opening_limit", double(opening_limit), "must lie in (0, pi]");
    return Validation{};
  }

 private:
  static constexpr double kPi = 3.141592653589793;
  static constexpr double kHalfPi = 1.5707963267948966;
};

template <typename Scalar_>
class Door {
 public:
  using Scalar = Scalar_;
  using Vector3 = vamm::Vector3<Scalar>;
  using Quaternion = Eigen::Quaternion<Scalar>;
  using Parameters = DoorParameters<Scalar>;

  explicit Door(const Parameters& parameters = Parameters()) : parameters_(parameters) {
    validation_ = validate();
    require(validation_);
    const Vector3 up = Vector3::UnitZ();
    panel_ = Vector3(std::cos(parameters_.yaw), std::sin(parameters_.yaw), Scalar(0));
    const Scalar side = parameters_.hinge_side == HingeSide::Left ? Scalar(1) : Scalar(-1);
    push_ = side * up.cross(panel_);
    hinge_axis_ = panel_.cross(push_);
    lever_axis_ = panel_.cross(up);
    Eigen::Matrix<Scalar, 3, 3> gripper;
    gripper.col(0) = -up;
    gripper.col(2) = push_;
    gripper.col(1) = push_.cross(-up);
    grasp_orientation_closed_ = from_rotation_matrix(gripper);
  }

  Validation validate() const noexcept { return parameters_.validate(); }
  bool valid() const noexcept { return validation_.valid(); }
  const Parameters& parameters() const noexcept { return parameters_; }

  Scalar lever_throw() const noexcept { return parameters_.lever_throw; }
  Scalar latch_release() const noexcept { return parameters_.latch_release; }
  bool lever_past_release(Scalar lever_angle) const noexcept {
    return lever_angle >= parameters_.latch_release;
  }

  // The hinge axis a (unit, vertical): a positive rotation about it opens the door.
  const Vector3& hinge_axis() const noexcept { return hinge_axis_; }
  const Vector3& hinge_position() const noexcept { return parameters_.hinge_position; }
  Vector3 panel_direction(Scalar door_angle = Scalar(0)) const noexcept { return swing(door_angle) * panel_; }
  Vector3 push_direction(Scalar door_angle = Scalar(0)) const noexcept { return swing(door_angle) * push_; }
  // The lever's rotation axis b: a positive lever angle presses the handle down.
  Vector3 lever_axis(Scalar door_angle = Scalar(0)) const noexcept { return swing(door_angle) * lever_axis_; }

  Vector3 lever_axis_point(Scalar door_angle = Scalar(0)) const noexcept {
    return about_hinge(door_angle, lever_axis_point_closed());
  }

  Vector3 grasp_position(Scalar lever_angle, Scalar door_angle) const noexcept {
    const Vector3 arm =
        Eigen::AngleAxis<Scalar>(lever_angle, lever_axis_) * (-parameters_.grasp_radius * panel_);
    return about_hinge(door_angle, lever_axis_point_closed() + arm);
  }

  Quaternion grasp_orientation(Scalar lever_angle, Scalar door_angle) const noexcept {
    const Quaternion lever(Eigen::AngleAxis<Scalar>(lever_angle, lever_axis_));
    return quat_mul(swing(door_angle), quat_mul(lever, grasp_orientation_closed_)).normalized();
  }

  Pose<Scalar> grasp_pose(Scalar lever_angle, Scalar door_angle) const noexcept {
    return Pose<Scalar>{grasp_position(lever_angle, door_angle), grasp_orientation(lever_angle, door_angle)};
  }

  // The lever axis point implied by a gripper frame that holds the bar: the pose less the lever's arm,
  // which turns rigidly with the gripper, so lever_axis_point(theta) for grasp_pose(phi, theta) at any
  // lever angle phi. Unlike the grasp point it lies on a circle about the hinge however the lever
  // turns, which makes it the point to fit the hinge to (HingeEstimator) from the measured tool pose.
  Vector3 lever_axis_point_held(const Pose<Scalar>& grasp) const noexcept {
    const Vector3 arm_in_gripper =
        grasp_orientation_closed_.conjugate() * (-parameters_.grasp_radius * panel_);
    return grasp.position - grasp.orientation.normalized() * arm_in_gripper;
  }

  // The twist [v; omega] (world axes) of the gripper frame held on the bar while the lever turns at
  // lever_rate and the door at door_rate: omega = theta' a + phi' b(theta), and each rotation moves the
  // grasp point about its own axis line (the hinge line, the lever line carried by the panel).
  Twist<Scalar> grasp_twist(Scalar lever_angle, Scalar door_angle, Scalar lever_rate,
                            Scalar door_rate) const noexcept {
    const Vector3 point = grasp_position(lever_angle, door_angle);
    const Vector3 lever = lever_axis(door_angle);
    Twist<Scalar> twist;
    twist.template head<3>() = door_rate * hinge_axis_.cross(point - parameters_.hinge_position) +
                               lever_rate * lever.cross(point - lever_axis_point(door_angle));
    twist.template tail<3>() = door_rate * hinge_axis_ + lever_rate * lever;
    return twist;
  }

 private:
  Vector3 lever_axis_point_closed() const noexcept {
    return parameters_.hinge_position + parameters_.lever_axis_distance * panel_ -
           parameters_.handle_standoff * push_ + parameters_.lever_height * Vector3::UnitZ();
  }

  Quaternion swing(Scalar door_angle) const noexcept {
    return Quaternion(Eigen::AngleAxis<Scalar>(door_angle, hinge_axis_));
  }

  Vector3 about_hinge(Scalar door_angle, const Vector3& point) const noexcept {
    return parameters_.hinge_position + swing(door_angle) * (point - parameters_.hinge_position);
  }

  Parameters parameters_;
  Validation validation_;
  Vector3 panel_;
  Vector3 push_;
  Vector3 hinge_axis_;
  Vector3 lever_axis_;
  Quaternion grasp_orientation_closed_;
};

// The door re-anchored on a hinge found from its motion (HingeEstimator's centre, world x, y), with its
// lever axis point observed at the door's closed angle (e.g. lever_axis_point_held of the measured tool
// pose as the swing starts). The fit fixes the hinge's place and the lever's distance from it, which
// give lever_axis_distance (the standoff kept) and the yaw of the closed panel; the observed point's
// height gives lever_height above the estimate's hinge floor point. The panel's free edge keeps its
// distance from the lever (a lock's backset is standard). The rest (side, standoff, the lever's own
// geometry and angles) is the estimate's. The result can fail validation (a fitted radius within the
// standoff, say): check it before building a Door from it.
template <typename Scalar>
DoorParameters<Scalar> door_about_hinge(const DoorParameters<Scalar>& estimate,
                                        const Eigen::Matrix<Scalar, 2, 1>& hinge_xy,
                                        const Vector3<Scalar>& closed_lever_axis_point) noexcept {
  DoorParameters<Scalar> door = estimate;
  const Eigen::Matrix<Scalar, 2, 1> radial = closed_lever_axis_point.template head<2>() - hinge_xy;
  const Scalar standoff = estimate.handle_standoff;
  const Scalar squared = radial.squaredNorm() - standoff * standoff;
  // Where the lever point sits, lever_axis_distance u - standoff n with n = side (up x u), is the panel
  // direction u turned by -side atan2(standoff, distance).
  const Scalar distance = squared > Scalar(0) ? std::sqrt(squared) : Scalar(0);
  const Scalar side = estimate.hinge_side == HingeSide::Left ? Scalar(1) : Scalar(-1);
  door.hinge_position.template head<2>() = hinge_xy;
  door.yaw = std::atan2(radial.y(), radial.x()) + side * std::atan2(standoff, distance);
  door.panel_width = estimate.panel_width + (distance - estimate.lever_axis_distance);
  door.lever_axis_distance = distance;
  door.lever_height = closed_lever_axis_point.z() - estimate.hinge_position.z();
  return door;
}

using DoorParametersd = DoorParameters<double>;
using Doord = Door<double>;

}  // namespace vamm
