#pragma once
// Heap-free damped least squares for small fixed-size matrices: the damped pseudo-inverse
// A^T (A A^T + lambda^2 I)^-1 of eq. 5 through a Cholesky factor, and a lower bound of the smallest
// singular value of A obtained from the inverse Gram matrix that the undamped pseudo-inverse needs
// anyway (no SVD, no eigensolver: those reference the heap even for fixed sizes).
#include <Eigen/Core>
#include <cmath>

#include "vamm/detail/cholesky.hpp"

namespace vamm::detail {

// A plain matrix type of any shape, including the 1 x n row vectors that Eigen insists be row-major.
template <typename Scalar, int Rows, int Cols, int MaxRows = Rows, int MaxCols = Cols>
using PlainMatrix =
    Eigen::Matrix<Scalar, Rows, Cols, (Rows == 1 && Cols != 1) ? Eigen::RowMajor : Eigen::ColMajor, MaxRows,
                  MaxCols>;

// Squarings in smallest_eigenvalue_from_inverse: 2^6 = 64th powers, so the bound is within a factor
// r^(-1/64) of lambda_min (r^(-1/128) on a singular value: 0.986 for r = 6, 0.995 for r = 2).
constexpr int kInverseSquarings = 6;

// Lower bound of lambda_min(S) for symmetric positive definite S, from W = S^-1:
//   r^(-1/k) lambda_min <= tr(W^k)^(-1/k) <= lambda_min,
// because tr(W^k) = sum_i lambda_i^-k lies between lambda_min^-k and r lambda_min^-k. W^k is formed by
// repeated squaring of a trace-normalised copy (entries stay in [0, 1], no overflow), and the bound is a
// smooth function of S: no start vector that could be orthogonal to the wanted eigenvector, and no
// jump when eigenvalues cross. It errs on the side of damping early, never late.
template <typename Derived>
typename Derived::Scalar smallest_eigenvalue_from_inverse(
    const Eigen::MatrixBase<Derived>& inverse) noexcept {
  using Scalar = typename Derived::Scalar;
  using Square = PlainMatrix<Scalar, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime,
                             Derived::MaxRowsAtCompileTime, Derived::MaxColsAtCompileTime>;
  const Scalar trace = inverse.trace();
  if (!(trace > Scalar(0)) || !std::isfinite(trace)) return Scalar(0);
  Square power = inverse / trace;
  Scalar inverse_root = trace;  // tr(W^(2^m))^(1/2^m), starting at m = 0
  Scalar exponent = Scalar(0.5);
  for (int m = 0; m < kInverseSquarings; ++m) {
    // For symmetric P with tr(P) = 1: tr(P^2) = |P|_F^2, and tr(W^(2k))^(1/2k) = tr(W^k)^(1/k)
    // tr(P^2)^(1/2k).
    const Scalar frobenius2 = power.squaredNorm();
    inverse_root *= std::pow(frobenius2, exponent);
    exponent *= Scalar(0.5);
    if (m + 1 < kInverseSquarings) {
      const Square squared = power.lazyProduct(power);
      power = squared / frobenius2;
    }
  }
  return Scalar(1) / inverse_root;
}

// Adaptive damping of eq. 5 (the classic law of Maciejewski and Klein / Chiaverini): zero while the
// smallest singular value is at or above the threshold, then lambda^2 = (1 - (sigma/threshold)^2)
// lambda_max^2, continuous at the threshold and reaching lambda_max at an exact singularity.
template <typename Scalar>
Scalar adaptive_damping_squared(Scalar sigma_min, Scalar threshold, Scalar max_damping) noexcept {
  if (!(sigma_min < threshold)) return Scalar(0);
  const Scalar ratio = sigma_min / threshold;
  return (Scalar(1) - ratio * ratio) * max_damping * max_damping;
}

// What one damped pseudo-inverse found out: sigma_min is the lower bound above (0 when A A^T is not
// numerically positive definite) and damping the lambda that was applied.
template <typename Scalar>
struct DampingOutcome {
  Scalar sigma_min = Scalar(0);
  Scalar damping = Scalar(0);
};

// pinv = A^T (A A^T + lambda^2 I)^-1 with lambda from adaptive_damping_squared. A is r x n with r small
// (the task dimension); the undamped inverse Gram matrix serves both the singular-value bound and, when
// no damping is needed, the pseudo-inverse itself, so a well-conditioned call costs one factorization.
// Returns false if no factorization succeeded (A A^T singular and max_damping == 0, or non-finite A).
template <typename DerivedA, typename DerivedP>
bool damped_pseudo_inverse(const Eigen::MatrixBase<DerivedA>& a, typename DerivedA::Scalar threshold,
                           typename DerivedA::Scalar max_damping, const Eigen::MatrixBase<DerivedP>& pinv_out,
                           DampingOutcome<typename DerivedA::Scalar>& outcome) noexcept {
  using Scalar = typename DerivedA::Scalar;
  constexpr int kRows = DerivedA::RowsAtCompileTime;
  constexpr int kMaxRows = DerivedA::MaxRowsAtCompileTime;
  using Gram = PlainMatrix<Scalar, kRows, kRows, kMaxRows, kMaxRows>;
  Eigen::MatrixBase<DerivedP>& pinv = const_cast<Eigen::MatrixBase<DerivedP>&>(pinv_out);

  const Gram gram = a.lazyProduct(a.transpose());
  Gram inverse = Gram::Identity(a.rows(), a.rows());
  Cholesky<Gram> llt(gram);
  const bool regular = llt.ok();
  if (regular) llt.solve_in_place(inverse);
  outcome.sigma_min = regular ? std::sqrt(smallest_eigenvalue_from_inverse(inverse)) : Scalar(0);

  const Scalar damping2 = adaptive_damping_squared(outcome.sigma_min, threshold, max_damping);
  outcome.damping = std::sqrt(damping2);
  if (damping2 > Scalar(0)) {
    Gram damped = gram;
    damped.diagonal().array() += damping2;
    if (!llt.compute(damped)) return false;
    inverse.setIdentity(a.rows(), a.rows());
    llt.solve_in_place(inverse);
  } else if (!regular) {
    return false;
  }
  pinv = a.transpose().lazyProduct(inverse);
  return true;
}

}  // namespace vamm::detail
