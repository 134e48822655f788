#pragma once
// Beyond the paper: a preferred range for each arm joint, kept by the null-space level below eq. 6's EE
// and base tasks. Its joint velocity is the descent of 1/2 gain d_i^2, d_i the distance of q_i to its
// range:
//   v_0,i = gain (clamp(q_i, lower_i, upper_i) - q_i),
// zero inside the range, so that it leaves the motion there as eq. 6 has it. Outside, the self-motion
// that both tasks leave free brings the joint back, with the time constant 1 / gain; a higher-priority
// task that needs the joint outside still takes it there.
//
// What it is for: keeping the elbow bent the way it starts. When the base task pulls the arm to its
// elbow stretch (Table 1's scenario 2: q4 = 0), J_b N loses rank and the arm may leave the stretch
// either way, as the sensors' noise decides; bent the other way, the elbow flips through the
// singularity at the joint's speed limit. A lower bound a little above the stretch decides for the side
// the arm came from. The same serves as a soft margin inside a joint's hard stops.
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "vamm/error.hpp"

namespace vamm {

template <typename Scalar_, int Joints_ = Eigen::Dynamic>
struct JointRangeKeeping {
  using Scalar = Scalar_;
  using JointVector = Eigen::Matrix<Scalar, Joints_, 1>;

  // Per arm joint [rad]; -inf / +inf leave that side free. Fixed sizes start free on both sides; a
  // dynamic size starts empty and must be given one entry per arm joint before gain is set.
  JointVector lower = free_side(-1);
  JointVector upper = free_side(1);
  Scalar gain = Scalar(0);  // 1/s; 0, the default, is off

  bool enabled() const noexcept { return gain > Scalar(0); }

  Validation validate() const noexcept {
    if (!(gain >= Scalar(0)) || !std::isfinite(gain))
      return Validation::failure("joint_range.gain", double(gain), "must be finite and >= 0");
    if (lower.size() != upper.size())
      return Validation::failure("joint_range.upper size", double(upper.size()),
                                 "must equal joint_range.lower's");
    for (Eigen::Index i = 0; i < lower.size(); ++i) {
      if (std::isnan(lower(i)) || lower(i) == std::numeric_limits<Scalar>::infinity())
        return Validation::failure("joint_range.lower", double(lower(i)), "must be a number below +inf");
      if (std::isnan(upper(i)) || upper(i) == -std::numeric_limits<Scalar>::infinity())
        return Validation::failure("joint_range.upper", double(upper(i)), "must be a number above -inf");
      if (lower(i) > upper(i))
        return Validation::failure("joint_range.lower", double(lower(i)),
                                   "must not exceed joint_range.upper");
    }
    return {};
  }

  // One entry per arm joint is needed only while it is on.
  Validation validate_for(Eigen::Index arm_joints) const noexcept {
    const Validation own = validate();
    if (!own || !enabled() || lower.size() == arm_joints) return own;
    return Validation::failure("joint_range.lower size", double(lower.size()),
                               "must equal the arm's joint count");
  }

  // out += v_0 for the arm joint positions q (one entry per joint, finite). out is taken const and cast,
  // Eigen's idiom for writing into a block expression such as v.tail(joints) passed as a temporary.
  template <typename DerivedQ, typename DerivedOut>
  void add_velocity(const Eigen::MatrixBase<DerivedQ>& q, const Eigen::MatrixBase<DerivedOut>& out) const
      noexcept {
    auto& sum = const_cast<Eigen::MatrixBase<DerivedOut>&>(out);
    sum += gain * (q.cwiseMax(lower).cwiseMin(upper) - q);
  }

 private:
  static JointVector free_side(int sign) noexcept {
    if constexpr (Joints_ == Eigen::Dynamic)
      return JointVector();
    else
      return JointVector::Constant(Scalar(sign) * std::numeric_limits<Scalar>::infinity());
  }
};

}  // namespace vamm
