#pragma once
// A test helper of the pose planners (door, valve): the twist of a sampled pose reference by central
// differences, the independent reference for the twist each planner returns.
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"

namespace vamm::testing {

// v = dp/dt and omega from q(t+h) (x) q(t-h)^-1, of sample(t, pose, twist) (its own twist unused).
template <typename Sampler>
Twist<double> finite_difference(const Sampler& sample, double t, double h = 1e-6) {
  Pose<double> ahead, behind;
  Twist<double> unused;
  sample(t + h, ahead, unused);
  sample(t - h, behind, unused);
  Twist<double> twist;
  twist.head<3>() = (ahead.position - behind.position) / (2 * h);
  twist.tail<3>() = quat_log(error_quaternion(ahead.orientation, behind.orientation)) / (2 * h);
  return twist;
}

}  // namespace vamm::testing
