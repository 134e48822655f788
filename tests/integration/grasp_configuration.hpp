#pragma once
// A test helper of the grasp scenes (door, valve): the arm configuration that puts the tool frame on
// the scene's "grasp" site frame, by Newton steps on the tool-site Jacobian.
#include <Eigen/SVD>

#include "vamm/sim/simulation.hpp"

namespace vamm::sim::testing {

// With the base parked at base_xy (yaw 0) and the arm starting from q0, the configuration whose tool frame
// is the grasp frame turned by `turn` (a rotation vector in the grasp frame's axes) about the grasp point.
// The simulation is left reset to it.
inline Coordinates grasp_configuration(Simulation& sim, const Eigen::Vector2d& base_xy,
                                       const Eigen::Vector3d& turn = Eigen::Vector3d::Zero()) {
  Coordinates q = Simulation::paper_q0();
  q.head<2>() = base_xy;
  for (int iteration = 0; iteration < 50; ++iteration) {
    sim.reset(q);
    const mjData* d = sim.physics().data();
    const int site = mj_name2id(sim.physics().model(), mjOBJ_SITE, "grasp");
    const Eigen::Vector3d target = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site);
    const Eigen::Matrix3d grasp_rotation =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
    const Eigen::Matrix3d target_rotation =
        grasp_rotation * (turn.norm() > 0.0
                              ? Eigen::AngleAxisd(turn.norm(), turn.normalized()).toRotationMatrix()
                              : Eigen::Matrix3d::Identity());
    const vamm::Pose<double> tool = sim.tool_pose();
    Vector6 error;
    error.head<3>() = target - tool.position;
    const Eigen::AngleAxisd rotation(target_rotation * tool.orientation.toRotationMatrix().transpose());
    error.tail<3>() = rotation.angle() * rotation.axis();
    if (error.norm() < 1e-12) break;
    q.tail<7>() += sim.arm_jacobian().jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(error);
  }
  sim.reset(q);
  return q;
}

}  // namespace vamm::sim::testing
