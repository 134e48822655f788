#pragma once
// The Kinova Gen3 7-DoF arm as a Chain, without URDF (firmware, benchmarks and core tests need it
// without urdfdom). Numbers from Kinova's public description (BSD-3), the same as
// sim/models/gen3/gen3.urdf; a test checks that the two chains agree.
#include <Eigen/Core>
#include <array>
#include <limits>

#include "vamm/chain.hpp"

namespace vamm {

// Distance of the paper's gripper tool point beyond the end-effector flange, along its z axis.
template <typename Scalar_>
constexpr Scalar_ kGen3ToolLength = Scalar_(0.12);

// Chain from base_link to a tool `tool_length` beyond end_effector_link along its z axis.
template <typename Scalar_>
Chain<Scalar_, 7> gen3_chain(Scalar_ tool_length = kGen3ToolLength<Scalar_>) {
  using Joint = ChainJoint<Scalar_>;
  const Scalar_ pi = Scalar_(EIGEN_PI);
  const long double inf = std::numeric_limits<long double>::infinity();
  struct Row {
    long double x, y, z, roll, lower, upper, velocity, effort;
  };
  // All joint axes are the local z; pitch and yaw of every origin are zero.
  const std::array<Row, 7> rows{{
      {0, 0, 0.15643, EIGEN_PI, -inf, inf, 1.3963, 39},
      {0, 0.005375, -0.12838, EIGEN_PI / 2, -2.41, 2.41, 1.3963, 39},
      {0, -0.21038, -0.006375, -EIGEN_PI / 2, -inf, inf, 1.3963, 39},
      {0, 0.006375, -0.21038, EIGEN_PI / 2, -2.66, 2.66, 1.3963, 39},
      {0, -0.20843, -0.006375, -EIGEN_PI / 2, -inf, inf, 1.2218, 9},
      {0, 0.00017505, -0.10593, EIGEN_PI / 2, -2.23, 2.23, 1.2218, 9},
      {0, -0.10593, -0.00017505, -EIGEN_PI / 2, -inf, inf, 1.2218, 9},
  }};
  typename Chain<Scalar_, 7>::JointList joints;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& row = rows[i];
    Joint& joint = joints[i];
    joint.origin = transform_from_xyz_rpy<Scalar_>(Scalar_(row.x), Scalar_(row.y), Scalar_(row.z),
                                                   Scalar_(row.roll), Scalar_(0), Scalar_(0));
    joint.type = JointType::Revolute;
    joint.lower = Scalar_(row.lower);
    joint.upper = Scalar_(row.upper);
    joint.velocity_limit = Scalar_(row.velocity);
    joint.effort_limit = Scalar_(row.effort);
  }
  // bracelet_link -> end_effector_link (fixed), then the tool point along the end-effector z.
  const auto flange =
      transform_from_xyz_rpy<Scalar_>(Scalar_(0), Scalar_(0), Scalar_(-0.061525), pi, Scalar_(0), Scalar_(0));
  auto tool = Eigen::Transform<Scalar_, 3, Eigen::Isometry>::Identity();
  tool.translation().z() = tool_length;
  return Chain<Scalar_, 7>(joints, flange * tool);
}

// The arm part of the paper's initial configuration q0 (Sec. 4.1): [0, 0, 0, 53 deg, 0, 37 deg, 0].
template <typename Scalar_>
Eigen::Matrix<Scalar_, 7, 1> gen3_q0() {
  const Scalar_ degree = Scalar_(EIGEN_PI / 180.0);
  Eigen::Matrix<Scalar_, 7, 1> q0;
  q0 << 0, 0, 0, 53 * degree, 0, 37 * degree, 0;
  return q0;
}

}  // namespace vamm
