// Kinematics of the paper's WMM: a Kinova Gen3 on a mecanum base at the initial configuration q0 of
// Sec. 4.1. Prints the EE pose (compare x_e0 = [0.538, -0.0246, 0.895] m, tool z along +x), the eq. 1
// Jacobian J = [J_qb G, J_m] (6 x 11) and the eq. 3 base-task Jacobian [G_b, 0] (2 x 11). Exits
// non-zero unless the EE is at x_e0 and J v matches a finite difference of the motion v produces.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>

#include "vamm/base.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace {

using Wmm = vamm::MobileManipulator<vamm::MecanumBased, vamm::Chain<double, 7>>;

void print_matrix(const char* name, const Eigen::MatrixXd& matrix) {
  std::printf("%s (%ld x %ld):\n", name, static_cast<long>(matrix.rows()), static_cast<long>(matrix.cols()));
  for (Eigen::Index r = 0; r < matrix.rows(); ++r) {
    for (Eigen::Index c = 0; c < matrix.cols(); ++c) std::printf(" %7.3f", matrix(r, c));
    std::printf("\n");
  }
}

}  // namespace

int main() {
  // A Ridgeback-class mecanum platform; the arm base at the world origin height as in the paper's x_e0.
  const vamm::MecanumBased base(0.0759, 0.319, 0.2755);
  Wmm wmm(base, vamm::gen3_chain<double>());

  Eigen::Matrix<double, 10, 1> q0;
  q0 << 0, 0, 0, vamm::gen3_q0<double>();
  if (wmm.update(q0) != vamm::Status::Ok) return 1;

  const Eigen::Vector3d p = wmm.ee_pose().translation();
  const Eigen::Matrix3d rotation = wmm.ee_pose().linear();
  std::printf("EE position at q0: [%.4f, %.4f, %.4f] m\n", p.x(), p.y(), p.z());
  std::printf("EE z axis at q0:   [%.3f, %.3f, %.3f]\n", rotation(0, 2), rotation(1, 2), rotation(2, 2));
  print_matrix("J = [J_qb G, J_m] (eq. 1)", wmm.ee_jacobian());
  print_matrix("[G_b, 0] for base rows x, y (eq. 3)", wmm.base_task_jacobian(vamm::kBasePositionTask));

  // J v against the EE motion when the inputs v act for a short time h (central difference).
  Eigen::Matrix<double, 11, 1> v;
  v << 1.0, -0.5, 0.8, 0.2, 0.1, -0.2, 0.3, 0.1, -0.1, 0.2, 0.05;
  const Eigen::Matrix<double, 10, 1> q_dot = wmm.coordinate_rates(v);
  const Eigen::Matrix<double, 6, 1> predicted = wmm.ee_jacobian() * v;
  const double h = 1e-6;
  Wmm probe = wmm;
  if (probe.update(q0 + h * q_dot) != vamm::Status::Ok) return 1;
  const Eigen::Isometry3d forward = probe.ee_pose();
  if (probe.update(q0 - h * q_dot) != vamm::Status::Ok) return 1;
  const Eigen::Isometry3d backward = probe.ee_pose();
  const Eigen::AngleAxisd turn(forward.linear() * backward.linear().transpose());
  Eigen::Matrix<double, 6, 1> measured;
  measured << (forward.translation() - backward.translation()) / (2 * h),
      turn.axis() * turn.angle() / (2 * h);
  const double mismatch = (predicted - measured).cwiseAbs().maxCoeff();
  std::printf("max |J v - finite difference| = %.2e\n", mismatch);

  const bool at_x_e0 = (p - Eigen::Vector3d(0.538, -0.025, 0.895)).cwiseAbs().maxCoeff() < 1e-3 &&
                       std::abs(rotation(0, 2) - 1.0) < 1e-9;
  if (!at_x_e0 || mismatch > 1e-7) {
    std::printf("FAILED\n");
    return 1;
  }
  return 0;
}
