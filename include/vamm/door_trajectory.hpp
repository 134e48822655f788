#pragma once
// The end-effector reference x_e^r(t) of the door-opening task (Sec. 4.3, Fig. 14), planned from
// (estimated) door parameters: a free-space move to the pre-grasp pose, the insertion onto the bar,
// the lever-press arc about the lever axis and the door-swing arc about the hinge with the lever held
// down. Every motion is timed by a minimum-jerk progress, so each piece starts and ends at rest and the
// reference velocity is continuous wherever pieces meet; the twist returned with each pose is its exact
// time derivative (world axes, [v; omega], omega as in eq. 12).
#include <cmath>

#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/door.hpp"
#include "vamm/error.hpp"
#include "vamm/pose.hpp"
#include "vamm/pose_motion.hpp"
#include "vamm/quaternion.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename Scalar_>
struct DoorTrajectoryParameters {
  using Scalar = Scalar_;
  Scalar pregrasp_distance = Scalar(0.10);  // the pre-grasp pose stands this far back along -n
  Scalar insert_duration = Scalar(2.0);     // pre-grasp -> grasp [s]
  Scalar press_duration = Scalar(3.0);      // lever 0 -> throw [s]
  Scalar swing_angle = Scalar(0.7);         // door opening target, 40 deg [rad]
  Scalar swing_duration = Scalar(8.0);      // door 0 -> swing_angle [s]

  Validation validate() const noexcept {
    if (!(pregrasp_distance >= Scalar(0)) || !std::isfinite(pregrasp_distance))
      return Validation::failure("pregrasp_distance", double(pregrasp_distance), "must be finite and >= 0");
    if (!detail::finite_positive(insert_duration))
      return Validation::failure("insert_duration", double(insert_duration), "must be > 0");
    if (!detail::finite_positive(press_duration))
      return Validation::failure("press_duration", double(press_duration), "must be > 0");
    if (!detail::finite_positive(swing_angle))
      return Validation::failure("swing_angle", double(swing_angle), "must be > 0");
    if (!detail::finite_positive(swing_duration))
      return Validation::failure("swing_duration", double(swing_duration), "must be > 0");
    return Validation{};
  }
};

template <typename Scalar_>
class DoorTrajectory {
 public:
  using Scalar = Scalar_;
  using Parameters = DoorTrajectoryParameters<Scalar>;

  DoorTrajectory(const Door<Scalar>& door, const Parameters& parameters = Parameters())
      : door_(door), parameters_(parameters) {
    validation_ = validate();
    require(validation_);
  }

  Validation validate() const noexcept { return validate(door_, parameters_); }
  // Whether a trajectory of these parameters about this door would be valid (without building it).
  static Validation validate(const Door<Scalar>& door, const Parameters& parameters) noexcept {
    const Validation own_door = door.validate();
    if (!own_door.valid()) return own_door;
    const Validation own = parameters.validate();
    if (!own.valid()) return own;
    if (!(parameters.swing_angle <= door.parameters().opening_limit))
      return Validation::failure("swing_angle", double(parameters.swing_angle),
                                 "exceeds the door's opening_limit");
    return Validation{};
  }
  bool valid() const noexcept { return validation_.valid(); }

  const Door<Scalar>& door() const noexcept { return door_; }
  const Parameters& parameters() const noexcept { return parameters_; }

  Pose<Scalar> grasp_pose() const noexcept { return door_.grasp_pose(Scalar(0), Scalar(0)); }
  Pose<Scalar> pregrasp_pose() const noexcept {
    Pose<Scalar> pose = grasp_pose();
    pose.position -= parameters_.pregrasp_distance * door_.push_direction();
    return pose;
  }

  // Pre-grasp -> grasp along the push direction, elapsed from the start of the insertion.
  Status insertion(Scalar elapsed, Pose<Scalar>& pose, Twist<Scalar>& twist) const noexcept {
    if (!valid()) return detail::at_rest(twist, Status::InvalidConfiguration);
    return minimum_jerk_pose(pregrasp_pose(), grasp_pose(), elapsed, parameters_.insert_duration, pose,
                             twist);
  }

  // The lever angle phi and its rate, press_elapsed from the start of the press (0 -> throw).
  detail::MinimumJerk<Scalar> lever_profile(Scalar press_elapsed) const noexcept {
    return detail::scaled(detail::minimum_jerk(press_elapsed, parameters_.press_duration),
                          door_.lever_throw());
  }

  // The door angle theta and its rate, swing_elapsed from the start of the swing (0 -> swing_angle).
  detail::MinimumJerk<Scalar> door_profile(Scalar swing_elapsed) const noexcept {
    return detail::scaled(detail::minimum_jerk(swing_elapsed, parameters_.swing_duration),
                          parameters_.swing_angle);
  }

  // The grasp frame carried by the lever and the panel: the press arc about the lever axis while
  // swing_elapsed <= 0, then the swing arc about the hinge with the lever held down. The swing may start
  // before the press has ended (when the latch lets go early); both rates then add.
  Status door_arc(Scalar press_elapsed, Scalar swing_elapsed, Pose<Scalar>& pose,
                  Twist<Scalar>& twist) const noexcept {
    if (!valid()) return detail::at_rest(twist, Status::InvalidConfiguration);
    if (!std::isfinite(press_elapsed) || !std::isfinite(swing_elapsed))
      return detail::at_rest(twist, Status::NonFiniteInput);
    return door_arc(lever_profile(press_elapsed), swing_elapsed, pose, twist);
  }

  // The same arcs with the lever's angle and rate given instead of the press's timing (a LeverRelease
  // profile after the latch has let go).
  Status door_arc(const detail::MinimumJerk<Scalar>& lever, Scalar swing_elapsed, Pose<Scalar>& pose,
                  Twist<Scalar>& twist) const noexcept {
    if (!valid()) return detail::at_rest(twist, Status::InvalidConfiguration);
    if (!std::isfinite(lever.progress) || !std::isfinite(lever.rate) || !std::isfinite(swing_elapsed))
      return detail::at_rest(twist, Status::NonFiniteInput);
    const detail::MinimumJerk<Scalar> swing = door_profile(swing_elapsed);
    pose = door_.grasp_pose(lever.progress, swing.progress);
    twist = door_.grasp_twist(lever.progress, swing.progress, lever.rate, swing.rate);
    return Status::Ok;
  }

  Scalar total_duration() const noexcept {
    return parameters_.insert_duration + parameters_.press_duration + parameters_.swing_duration;
  }

 private:
  Door<Scalar> door_;
  Parameters parameters_;
  Validation validation_;
};

using DoorTrajectoryParametersd = DoorTrajectoryParameters<double>;
using DoorTrajectoryd = DoorTrajectory<double>;

}  // namespace vamm
