#pragma once
// The peer: Orocos KDL chains of the same robot, built from the same URDF through kdl_parser, so that
// both libraries time the same kinematics.
#include <benchmark/benchmark.h>
#include <kdl/chain.hpp>
#include <kdl/jntarray.hpp>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "bench_support.hpp"
#include "vamm/gen3.hpp"

namespace vamm::bench {

// base_link -> end_effector_link of the Gen3 URDF, then a fixed tool `tool_length` along the
// end-effector z axis (the paper's gripper point). Throws std::runtime_error if the URDF is unusable.
KDL::Chain kdl_gen3_chain(const std::string& urdf_path, double tool_length = kGen3ToolLength<double>);

// The 10-joint chain of the mobile manipulator: prismatic world x, prismatic world y, yaw about the
// world z (the base pose q_b = [x, y, theta] as joints), the arm mount (translation, then yaw), the
// Gen3 and its tool. Its joint rates are q_b' and q_m', so its Jacobian is J_q = [J_b, J_m] of eq. 1.
KDL::Chain kdl_wmm_chain(const std::string& urdf_path, const Eigen::Vector3d& mount_translation,
                         double mount_yaw, double tool_length = kGen3ToolLength<double>);

// Builds a peer chain for a benchmark case from the URDF; on failure the case is reported as an error
// (which fails the run) instead of aborting every other case.
template <typename Builder, typename... Arguments>
bool load_kdl_chain(benchmark::State& state, KDL::Chain& chain, Builder build,
                    const Arguments&... arguments) {
  try {
    chain = build(gen3_urdf_path(), arguments...);
    return true;
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
    return false;
  }
}

template <typename Derived>
KDL::JntArray to_kdl(const Eigen::MatrixBase<Derived>& q) {
  KDL::JntArray array(static_cast<unsigned int>(q.size()));
  array.data = q;
  return array;
}

}  // namespace vamm::bench
