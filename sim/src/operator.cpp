#include "vamm/sim/operator.hpp"

#include <algorithm>

#include "vamm/quaternion.hpp"

namespace vamm::sim {

OperatorParameters sample_operator(const OperatorParameters& nominal, const OperatorVariation& variation,
                                   std::mt19937_64& random) {
  auto factor = [&random](double spread) {
    return std::uniform_real_distribution<double>(1 - spread, 1 + spread)(random);
  };
  OperatorParameters drawn = nominal;
  drawn.stiffness *= factor(variation.stiffness);
  drawn.damping *= factor(variation.damping);
  drawn.displacement *= factor(variation.displacement);
  drawn.duration *= factor(variation.duration);
  const double offset = std::uniform_real_distribution<double>(-variation.timing, variation.timing)(random);
  drawn.start_time = std::max(0.0, drawn.start_time + offset);
  drawn.release_time = std::max(drawn.start_time, drawn.release_time + offset);
  return drawn;
}

Operator::Operator(const OperatorParameters& parameters) : parameters_(parameters) {}

void Operator::grab(const Eigen::Vector3d& tool_position, const Eigen::Quaterniond& tool_orientation) {
  grabbed_ = true;
  start_ = tool_position;
  orientation_ = tool_orientation;
}

// Minimum-jerk progress s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 and its time derivative.
double Operator::progress(double t) const {
  if (!(parameters_.duration > 0)) return t >= parameters_.start_time ? 1.0 : 0.0;
  const double tau = std::clamp((t - parameters_.start_time) / parameters_.duration, 0.0, 1.0);
  return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
}

double Operator::progress_rate(double t) const {
  if (!(parameters_.duration > 0)) return 0.0;
  const double tau = (t - parameters_.start_time) / parameters_.duration;
  if (tau <= 0 || tau >= 1) return 0.0;
  return 30 * tau * tau * (1 - tau) * (1 - tau) / parameters_.duration;
}

Eigen::Vector3d Operator::anchor(double t) const { return start_ + progress(t) * parameters_.displacement; }

Eigen::Vector3d Operator::anchor_velocity(double t) const {
  return progress_rate(t) * parameters_.displacement;
}

Eigen::Matrix<double, 6, 1> Operator::wrench(double t, const Eigen::Vector3d& tool_position,
                                             const Eigen::Quaterniond& tool_orientation,
                                             const Eigen::Matrix<double, 6, 1>& tool_twist) const {
  Eigen::Matrix<double, 6, 1> result = Eigen::Matrix<double, 6, 1>::Zero();
  if (!holding(t)) return result;
  result.head<3>() = parameters_.stiffness * (anchor(t) - tool_position) +
                     parameters_.damping * (anchor_velocity(t) - tool_twist.head<3>());
  // eq. 8's error (short way) turns the tool back toward the orientation it had when grabbed.
  result.tail<3>() =
      parameters_.rotational_stiffness * 2 * orientation_error(orientation_, tool_orientation) -
      parameters_.rotational_damping * tool_twist.tail<3>();
  return result;
}

}  // namespace vamm::sim
