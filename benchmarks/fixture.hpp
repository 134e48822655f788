#pragma once
// The robot and the operating point every case uses: the Gen3 on the mecanum base of the simulation
// model (sim/models/wmm.xml: r 0.0762 m, lx 0.25 m, ly 0.24 m, arm mounted at (0.20, 0, 0.30) m),
// at a well-conditioned configuration so that the single-task pseudo-inverses of all libraries are
// unique and comparable.
#include <Eigen/Core>

#include "vamm/base.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace vamm::bench {

using Wmm = MobileManipulator<MecanumBase<double>, Chain<double, 7>>;
constexpr int kWmmCoordinates = Wmm::kCoordinates;  // 10
constexpr int kWmmInputs = Wmm::kInputs;            // 11

inline Eigen::Vector3d wmm_mount_translation() { return Eigen::Vector3d(0.20, 0.0, 0.30); }
constexpr double kWmmMountYaw = 0.0;
// A wheel speed limit of 20 rad/s: 1.5 m/s at r = 0.0762 m, more than the base's servos follow.
constexpr double kWmmWheelSpeedLimit = 20.0;

inline Wmm make_wmm() {
  const Eigen::Vector3d mount = wmm_mount_translation();
  return Wmm(MecanumBase<double>(0.0762, 0.25, 0.24), gen3_chain<double>(),
             mount_from_xyz_yaw(mount.x(), mount.y(), mount.z(), kWmmMountYaw), kWmmWheelSpeedLimit);
}

// Arm joints away from the aligned-axes configurations of q0 (joints 1 and 3 are collinear there).
inline Eigen::Matrix<double, 7, 1> gen3_test_configuration() {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.3, 0.5, -0.4, 1.2, 0.6, 0.8, -0.2;
  return q;
}

// q = [x, y, theta, q_m]: the base off the origin and turned, so that no column is trivially axis-aligned.
inline Eigen::Matrix<double, kWmmCoordinates, 1> wmm_test_configuration() {
  Eigen::Matrix<double, kWmmCoordinates, 1> q;
  q << 0.4, -0.3, 0.7, gen3_test_configuration();
  return q;
}

// A task twist of the size the door trial commands: centimetres and a few degrees per second.
inline Eigen::Matrix<double, 6, 1> ee_test_twist() {
  Eigen::Matrix<double, 6, 1> twist;
  twist << 0.05, -0.03, 0.02, 0.05, -0.08, 0.1;
  return twist;
}

template <typename A, typename B>
double max_abs_difference(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace vamm::bench
