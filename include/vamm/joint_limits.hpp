#pragma once
// Beyond the paper: the arm's joint position limits (the chain's stops, e.g. from the URDF) turned into
// hard bounds on the joint velocities, which the resolution then enforces (PrioritizedResolution::
// set_velocity_bounds; scaled or held in the null space, redundancy.hpp's LimitHandling). Towards a stop
// at distance d beyond the margin, a joint may move at most
//   min(d / dt, sqrt(2 a d)),
// the speed from which it still stops at the margin under the deceleration a, and no faster than reaches
// the margin within one cycle of dt; at or past the margin it may only move away. Far from the stops
// the bound exceeds the joint's velocity limit and changes nothing. Unlike JointRangeKeeping, which
// steers the self-motion and yields to both tasks, these bounds hold against every level: a task that
// needs a joint past its stop gives way instead.
#include <Eigen/Core>
#include <cmath>

#include "vamm/error.hpp"

namespace vamm {

template <typename Scalar_>
struct JointPositionLimits {
  using Scalar = Scalar_;
  Scalar deceleration = Scalar(0);  // rad/s^2 a joint is assumed to brake at; 0, the default, is off
  Scalar margin = Scalar(0);        // rad kept clear inside each stop (the servo's lag, a safety band)

  bool enabled() const noexcept { return deceleration > Scalar(0); }

  Validation validate() const noexcept {
    if (!(deceleration >= Scalar(0)) || !std::isfinite(deceleration))
      return Validation::failure("joint_limits.deceleration", double(deceleration),
                                 "must be finite and >= 0");
    if (!(margin >= Scalar(0)) || !std::isfinite(margin))
      return Validation::failure("joint_limits.margin", double(margin), "must be finite and >= 0");
    return {};
  }

  // With the chain's stops: the margins of a joint must leave it room, lower + margin <= upper - margin.
  template <typename DerivedLo, typename DerivedUp>
  Validation validate_for(const Eigen::MatrixBase<DerivedLo>& lower,
                          const Eigen::MatrixBase<DerivedUp>& upper) const noexcept {
    const Validation own = validate();
    if (!own || !enabled()) return own;
    for (Eigen::Index i = 0; i < lower.size(); ++i)
      if (lower(i) + margin > upper(i) - margin)
        return Validation::failure("joint_limits.margin", double(margin),
                                   "leaves no room between a joint's stops (2 margin > upper - lower)");
    return {};
  }

  // The largest speed towards a stop whose margin is `distance` away (<= 0: at or past it, so 0).
  Scalar approach_speed(Scalar distance, Scalar dt) const noexcept {
    if (!(distance > Scalar(0))) return Scalar(0);
    return std::fmin(distance / dt, std::sqrt(Scalar(2) * deceleration * distance));
  }

  // Velocity bounds of joints at q between stops lower_stop and upper_stop (infinite for a continuous
  // joint: no bound). Out-parameters taken const and cast, Eigen's idiom for writing into blocks.
  template <typename DerivedQ, typename DerivedS, typename DerivedLo, typename DerivedUp>
  void velocity_bounds(const Eigen::MatrixBase<DerivedQ>& q, const Eigen::MatrixBase<DerivedS>& lower_stop,
                       const Eigen::MatrixBase<DerivedS>& upper_stop, Scalar dt,
                       const Eigen::MatrixBase<DerivedLo>& lower_out,
                       const Eigen::MatrixBase<DerivedUp>& upper_out) const noexcept {
    auto& lower = const_cast<Eigen::MatrixBase<DerivedLo>&>(lower_out);
    auto& upper = const_cast<Eigen::MatrixBase<DerivedUp>&>(upper_out);
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      lower(i) = -approach_speed(q(i) - (lower_stop(i) + margin), dt);
      upper(i) = approach_speed((upper_stop(i) - margin) - q(i), dt);
    }
  }
};

}  // namespace vamm
