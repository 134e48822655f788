#pragma once
// The end-effector reference of the valve-turning task (beyond the paper), planned from (estimated)
// valve parameters: the insertion from a pre-grasp pose straight onto the rim along the stem, then the
// turn of the held rim about the stem. Each motion is timed by a minimum-jerk progress, so each starts
// and ends at rest; the twist returned with each pose is its exact time derivative (world axes,
// [v; omega], omega as in eq. 12). The free-space move to the pre-grasp pose is the caller's
// (minimum_jerk_pose), as the door's.
#include <cmath>

#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/error.hpp"
#include "vamm/pose.hpp"
#include "vamm/pose_motion.hpp"
#include "vamm/status.hpp"
#include "vamm/valve.hpp"

namespace vamm {

template <typename Scalar_>
struct ValveTrajectoryParameters {
  using Scalar = Scalar_;
  Scalar pregrasp_distance = Scalar(0.10);       // the pre-grasp pose stands this far out along s
  Scalar insert_duration = Scalar(2.0);          // pre-grasp -> grasp [s]
  Scalar turn_angle = Scalar(1.5707963267948966);  // 90 deg, positive opens [rad]
  Scalar turn_duration = Scalar(6.0);            // valve 0 -> turn_angle [s]

  Validation validate() const noexcept {
    if (!(pregrasp_distance >= Scalar(0)) || !std::isfinite(pregrasp_distance))
      return Validation::failure("pregrasp_distance", double(pregrasp_distance), "must be finite and >= 0");
    if (!detail::finite_positive(insert_duration))
      return Validation::failure("insert_duration", double(insert_duration), "must be > 0");
    // One grasp turns the wheel at most half a revolution either way: the wrist can follow the rim that
    // far, a longer turn needs a regrasp (a second trajectory from the angle reached).
    if (!(std::abs(turn_angle) > Scalar(0)) || !(std::abs(turn_angle) <= Scalar(kPi)))
      return Validation::failure("turn_angle", double(turn_angle), "must lie in [-pi, pi] and not be 0");
    if (!detail::finite_positive(turn_duration))
      return Validation::failure("turn_duration", double(turn_duration), "must be > 0");
    return Validation{};
  }

 private:
  static constexpr double kPi = 3.141592653589793;
};

template <typename Scalar_>
class ValveTrajectory {
 public:
  using Scalar = Scalar_;
  using Parameters = ValveTrajectoryParameters<Scalar>;

  ValveTrajectory(const Valve<Scalar>& valve, const Parameters& parameters = Parameters())
      : valve_(valve), parameters_(parameters) {
    validation_ = validate();
    require(validation_);
  }

  Validation validate() const noexcept {
    const Validation own_valve = valve_.validate();
    return own_valve.valid() ? parameters_.validate() : own_valve;
  }
  bool valid() const noexcept { return validation_.valid(); }

  const Valve<Scalar>& valve() const noexcept { return valve_; }
  const Parameters& parameters() const noexcept { return parameters_; }

  Pose<Scalar> grasp_pose() const noexcept { return valve_.grasp_pose(Scalar(0)); }
  Pose<Scalar> pregrasp_pose() const noexcept {
    Pose<Scalar> pose = grasp_pose();
    pose.position += parameters_.pregrasp_distance * valve_.stem_axis();
    return pose;
  }

  // Pre-grasp -> grasp along -s, elapsed from the start of the insertion.
  Status insertion(Scalar elapsed, Pose<Scalar>& pose, Twist<Scalar>& twist) const noexcept {
    if (!valid()) return detail::at_rest(twist, Status::InvalidConfiguration);
    return minimum_jerk_pose(pregrasp_pose(), grasp_pose(), elapsed, parameters_.insert_duration, pose,
                             twist);
  }

  // The valve angle and its rate, turn_elapsed from the start of the turn (0 -> turn_angle).
  detail::MinimumJerk<Scalar> turn_profile(Scalar turn_elapsed) const noexcept {
    return detail::scaled(detail::minimum_jerk(turn_elapsed, parameters_.turn_duration),
                          parameters_.turn_angle);
  }

  // The gripper frame carried by the rim about the stem, turn_elapsed from the start of the turn.
  Status turn(Scalar turn_elapsed, Pose<Scalar>& pose, Twist<Scalar>& twist) const noexcept {
    if (!valid()) return detail::at_rest(twist, Status::InvalidConfiguration);
    if (!std::isfinite(turn_elapsed)) return detail::at_rest(twist, Status::NonFiniteInput);
    const detail::MinimumJerk<Scalar> angle = turn_profile(turn_elapsed);
    pose = valve_.grasp_pose(angle.progress);
    twist = valve_.grasp_twist(angle.progress, angle.rate);
    return Status::Ok;
  }

  Scalar total_duration() const noexcept { return parameters_.insert_duration + parameters_.turn_duration; }

 private:
  Valve<Scalar> valve_;
  Parameters parameters_;
  Validation validation_;
};

using ValveTrajectoryParametersd = ValveTrajectoryParameters<double>;
using ValveTrajectoryd = ValveTrajectory<double>;

}  // namespace vamm
