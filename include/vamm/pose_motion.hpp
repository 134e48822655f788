#pragma once
// Pose references between two poses: a minimum-jerk move from rest to rest, and a blend that carries a
// moving reference onto another. The planners of the contact tasks (door, valve) build on both; each
// returns the exact time derivative of its pose, world axes, [v; omega] (omega as in eq. 12).
#include <cmath>

#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"
#include "vamm/status.hpp"

namespace vamm {

namespace detail {

// A planner that cannot answer leaves the reference at rest: zero twist, and the status that says why.
template <typename Scalar_>
Status at_rest(Twist<Scalar_>& twist, Status status) noexcept {
  twist.setZero();
  return status;
}

}  // namespace detail

// A minimum-jerk move between two poses: the position along the straight line, the orientation along
// the shortest rotation, q(s) = exp(s v) (x) q_from with v the rotation vector of q_to (x) q_from^-1, so
// that omega = s' v exactly.
template <typename Scalar_>
Status minimum_jerk_pose(const Pose<Scalar_>& from, const Pose<Scalar_>& to, Scalar_ elapsed,
                         Scalar_ duration, Pose<Scalar_>& pose, Twist<Scalar_>& twist) noexcept {
  if (!from.is_finite() || !to.is_finite() || !std::isfinite(elapsed) || !std::isfinite(duration))
    return detail::at_rest(twist, Status::NonFiniteInput);
  const detail::MinimumJerk<Scalar_> m = detail::minimum_jerk(elapsed, duration);
  const Vector3<Scalar_> offset = to.position - from.position;
  const Vector3<Scalar_> rotation =
      quat_log(error_quaternion(to.orientation.normalized(), from.orientation.normalized()));
  pose.position = from.position + m.progress * offset;
  pose.orientation =
      quat_mul(quat_exp((m.progress * rotation).eval()), from.orientation.normalized()).normalized();
  twist.template head<3>() = m.rate * offset;
  twist.template tail<3>() = m.rate * rotation;
  return Status::Ok;
}

// A moving pose carried from one reference (a) onto another (b) by a progress s(t) with rate s'(t) (a
// minimum-jerk blend from 0 to 1): the position a + s (b - a), the orientation exp(s v) (x) q_a with v
// the rotation vector of q_b (x) q_a^-1, and their rates. The linear rate is exact; the angular rate
// omega_a + s' v + s (omega_b - omega_a) is right to first order in |v| (its error is O(|v|^2 |omega|),
// and zero at s = 0 and s = 1): re-planned references differ by the small rotation of an estimate's
// error, a hundredth of a radian, which makes the error 1e-4 of the rate.
template <typename Scalar_>
void blend_poses(const Pose<Scalar_>& a, const Twist<Scalar_>& a_twist, const Pose<Scalar_>& b,
                 const Twist<Scalar_>& b_twist, const detail::MinimumJerk<Scalar_>& s, Pose<Scalar_>& pose,
                 Twist<Scalar_>& twist) noexcept {
  const Vector3<Scalar_> offset = b.position - a.position;
  const Vector3<Scalar_> rotation = quat_log(error_quaternion(b.orientation, a.orientation));
  pose.position = a.position + s.progress * offset;
  pose.orientation = quat_mul(quat_exp((s.progress * rotation).eval()), a.orientation).normalized();
  twist = a_twist + s.progress * (b_twist - a_twist);
  twist.template head<3>() += s.rate * offset;
  twist.template tail<3>() += s.rate * rotation;
}

}  // namespace vamm
