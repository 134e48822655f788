#pragma once
// The robot and the operating point every case uses: the Gen3 on a mecanum base (REFERENCE section 3,
// 4), at a well-conditioned configuration so that the single-task pseudo-inverses of all libraries
// are unique and comparable.
#include <Eigen/Core>

#include "vamm/gen3.hpp"

namespace vamm::bench {

// Arm joints away from the aligned-axes configurations of q0 (joints 1 and 3 are collinear there).
inline Eigen::Matrix<double, 7, 1> gen3_test_configuration() {
  Eigen::Matrix<double, 7, 1> q;
  q << 0.3, 0.5, -0.4, 1.2, 0.6, 0.8, -0.2;
  return q;
}

inline double max_abs_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff();
}

}  // namespace vamm::bench
