#pragma once
// How well conditioned a serial arm is, and which way its joints should move to improve it: the damped
// log-manipulability m(q) = 1/2 log det(J J^T + lambda^2 I) of its geometric Jacobian J (6 x n, rows
// [v; w] of the tool point, columns from the root to the tip) and its gradient dm/dq, in closed form.
//
// Why: a joint-torque-based wrench estimate inverts J^T, so joint-torque errors reach it amplified by up
// to 1 / sigma_min(J), and the paper's eq. 5 damps the EE task where sigma_min falls. m is the sum of
// log sigma_i (lambda = 0: Yoshikawa's measure, in logarithms), so its gradient weighs each singular
// value by 1 / sigma_i and pushes hardest on the smallest. lambda > 0 keeps m and its gradient finite at
// a singularity: |dm/dq_i| <= |dJ/dq_i| / (2 lambda).
//
// The gradient needs dJ/dq_i, which for a serial chain follows from J's own columns (joint i turns, by
// w_i, or shifts, by v_i, everything beyond it, the tool point included):
//   i < c:   dJ_c/dq_i = [w_i x v_c; w_i x w_c]   (column c is carried along as a whole)
//   i >= c:  dJ_c/dq_i = [w_c x v_i; 0]           (only the tool point moves, by column i's v)
// for revolute and prismatic joints alike (a prismatic column has w = 0). Then, with M = (J J^T +
// lambda^2 I)^-1, dm/dq_i = 1/2 tr(M (dJ_i J^T + J dJ_i^T)) = sum_c (M J_c) . dJ_c/dq_i.
// Everything is 6-vectors and one 6 x 6 factorization: heap-free for any n, O(n^2).
#include <Eigen/Core>
#include <Eigen/Geometry>  // cross()
#include <cmath>

#include "vamm/detail/cholesky.hpp"
#include "vamm/detail/finite.hpp"
#include "vamm/status.hpp"

namespace vamm {

// dJ_c/dq_i of a serial chain's geometric Jacobian (see above).
template <typename DerivedJ>
Eigen::Matrix<typename DerivedJ::Scalar, 6, 1> jacobian_column_derivative(
    const Eigen::MatrixBase<DerivedJ>& jacobian, Eigen::Index joint, Eigen::Index column) noexcept {
  using Vector3 = Eigen::Matrix<typename DerivedJ::Scalar, 3, 1>;
  Eigen::Matrix<typename DerivedJ::Scalar, 6, 1> derivative;
  const Vector3 w_column = jacobian.col(column).template tail<3>();
  if (joint < column) {
    const Vector3 w_joint = jacobian.col(joint).template tail<3>();
    derivative.template head<3>() = w_joint.cross(Vector3(jacobian.col(column).template head<3>()));
    derivative.template tail<3>() = w_joint.cross(w_column);
  } else {
    derivative.template head<3>() = w_column.cross(Vector3(jacobian.col(joint).template head<3>()));
    derivative.template tail<3>().setZero();
  }
  return derivative;
}

namespace detail {

template <typename DerivedJ>
using Matrix6Of = Eigen::Matrix<typename DerivedJ::Scalar, 6, 6>;

// J J^T + lambda^2 I factored, as a sum of the columns' outer products (fixed 6 x 6, whatever n).
template <typename DerivedJ>
Status factor_damped_gram(const Eigen::MatrixBase<DerivedJ>& jacobian, typename DerivedJ::Scalar damping,
                          Cholesky<Matrix6Of<DerivedJ>>& factor) noexcept {
  using Scalar = typename DerivedJ::Scalar;
  static_assert(DerivedJ::RowsAtCompileTime == 6 || DerivedJ::RowsAtCompileTime == Eigen::Dynamic,
                "the Jacobian has rows [v; w]");
  eigen_assert(jacobian.rows() == 6);
  if (!std::isfinite(damping) || !all_finite(jacobian)) return Status::NonFiniteInput;
  if (damping < Scalar(0)) return Status::InvalidConfiguration;
  Matrix6Of<DerivedJ> gram = Matrix6Of<DerivedJ>::Identity() * (damping * damping);
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
    const Eigen::Matrix<Scalar, 6, 1> column = jacobian.col(c);
    gram.noalias() += column * column.transpose();
  }
  if (!all_finite(gram) || !factor.compute(gram)) return Status::NumericalFailure;
  return Status::Ok;
}

}  // namespace detail

// m = 1/2 log det(J J^T + lambda^2 I) into `value`. NonFiniteInput for a non-finite J or damping,
// InvalidConfiguration for damping < 0, NumericalFailure where J J^T + lambda^2 I is numerically singular
// (lambda = 0 at a singularity); `value` is unchanged then.
template <typename DerivedJ>
Status log_manipulability(const Eigen::MatrixBase<DerivedJ>& jacobian, typename DerivedJ::Scalar damping,
                          typename DerivedJ::Scalar& value) noexcept {
  detail::Cholesky<detail::Matrix6Of<DerivedJ>> factor;
  const Status status = detail::factor_damped_gram(jacobian, damping, factor);
  if (ok(status)) value = factor.log_determinant() / 2;
  return status;
}

// The same m into `value` and dm/dq (one entry per column of J) into `gradient`, which is zero on error.
template <typename DerivedJ, typename DerivedG>
Status log_manipulability(const Eigen::MatrixBase<DerivedJ>& jacobian, typename DerivedJ::Scalar damping,
                          typename DerivedJ::Scalar& value, Eigen::MatrixBase<DerivedG>& gradient) noexcept {
  using Scalar = typename DerivedJ::Scalar;
  eigen_assert(gradient.size() == jacobian.cols());
  gradient.setZero();
  detail::Cholesky<detail::Matrix6Of<DerivedJ>> factor;
  const Status status = detail::factor_damped_gram(jacobian, damping, factor);
  if (!ok(status)) return status;
  detail::Matrix6Of<DerivedJ> inverse;
  factor.inverse(inverse);
  // (M J_c) . dJ_c/dq_i with the cross products moved out of the inner loop (x . (y x z) = y . (z x x)):
  //   i < c:   w_i . (v_c x (M J_c)_v + w_c x (M J_c)_w),   i >= c:  v_i . ((M J_c)_v x w_c).
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  for (Eigen::Index c = 0; c < jacobian.cols(); ++c) {
    const Eigen::Matrix<Scalar, 6, 1> weighted = inverse * jacobian.col(c);  // M J_c
    const Vector3 v_c = jacobian.col(c).template head<3>(), w_c = jacobian.col(c).template tail<3>();
    const Vector3 weighted_v = weighted.template head<3>(), weighted_w = weighted.template tail<3>();
    const Vector3 before = v_c.cross(weighted_v) + w_c.cross(weighted_w);
    const Vector3 after = weighted_v.cross(w_c);
    for (Eigen::Index i = 0; i < c; ++i) gradient(i) += jacobian.col(i).template tail<3>().dot(before);
    for (Eigen::Index i = c; i < jacobian.cols(); ++i)
      gradient(i) += jacobian.col(i).template head<3>().dot(after);
  }
  value = factor.log_determinant() / 2;
  return Status::Ok;
}

}  // namespace vamm
