#pragma once
// Heap-free damped least squares for small fixed-size matrices: the damped pseudo-inverse
// A^T (A A^T + lambda^2 I)^-1 of eq. 5 through a Cholesky factor (in closed form for two rows), and a
// lower bound of the smallest singular value of A obtained from the inverse Gram matrix that the
// undamped pseudo-inverse needs anyway (no SVD, no eigensolver: those reference the heap even for
// fixed sizes).
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>

#include "vamm/detail/cholesky.hpp"
#include "vamm/detail/static_for.hpp"

namespace vamm::detail {

// A plain matrix type of any shape, including the 1 x n row vectors that Eigen insists be row-major.
template <typename Scalar, int Rows, int Cols, int MaxRows = Rows, int MaxCols = Cols>
using PlainMatrix =
    Eigen::Matrix<Scalar, Rows, Cols, (Rows == 1 && Cols != 1) ? Eigen::RowMajor : Eigen::ColMajor, MaxRows,
                  MaxCols>;

// Squarings in smallest_eigenvalue_from_inverse: the bound is taken on W^16 (see there).
constexpr int kInverseSquarings = 4;

// P <- P^2 * scale for symmetric P: (P^2)(0..j, j) = P(0..j, :) P(:, j) on the upper triangle only,
// then mirrored, so the result is exactly symmetric and costs about half a full product. For fixed
// sizes every column is a fixed-size block product (unrolled); dynamic sizes use the same by blocks.
template <int Column, typename Square>
void symmetric_square_column(const Square& p, Square& power, typename Square::Scalar scale) noexcept {
  power.col(Column).template head<Column + 1>().noalias() =
      scale * p.template topRows<Column + 1>().lazyProduct(p.col(Column));
  power.row(Column).template head<Column>() = power.col(Column).template head<Column>().transpose();
}

template <typename Square>
void symmetric_square_scaled(Square& power, typename Square::Scalar scale) noexcept {
  const Square p = power;
  if constexpr (Square::RowsAtCompileTime != Eigen::Dynamic) {
    for_range(Fixed<0>{}, Fixed<Square::RowsAtCompileTime>{},
              [&](auto j) { symmetric_square_column<decltype(j)::value>(p, power, scale); });
  } else {
    for (Eigen::Index j = 0; j < p.cols(); ++j) {
      power.col(j).head(j + 1).noalias() = scale * p.topRows(j + 1).lazyProduct(p.col(j));
      power.row(j).head(j) = power.col(j).head(j).transpose();
    }
  }
}

// Upper bound of lambda_max(P) for symmetric P with tr(P) = 1 and eigenvalues >= 0, from r = rows and
// f = |P|_F^2 = tr(P^2) (Wolkowicz and Styan, 1980): lambda_max <= m + s sqrt(r - 1), with m = 1/r the
// mean eigenvalue and s^2 = f/r - m^2 their variance. Exact for r <= 2 and whenever all eigenvalues but
// the largest are equal; never above lambda_max (1 + sqrt(r)) / 2, because f <= lambda_max tr(P).
template <typename Scalar>
Scalar largest_eigenvalue_bound(Scalar frobenius2, Eigen::Index rows) noexcept {
  const Scalar r = Scalar(rows);
  const Scalar mean = Scalar(1) / r;
  const Scalar variance = frobenius2 * mean - mean * mean;
  return mean + std::sqrt(std::max(variance, Scalar(0)) * (r - Scalar(1)));
}

// x^(2^n) by n squarings (an infinite x stays infinite).
template <typename Scalar>
Scalar power_of_two_power(Scalar x, int n) noexcept {
  for (int i = 0; i < n; ++i) x *= x;
  return x;
}

// Lower bound of lambda_min(S) for symmetric positive definite S, from W = S^-1: 1 / lambda_max(W),
// with lambda_max(W) bounded through W^16. W^16 is formed by repeated squaring of a trace-normalised
// copy (entries stay in [0, 1], no overflow), and largest_eigenvalue_bound is applied to it: its
// factor c = (1 + sqrt(r)) / 2 shrinks to its 16th root, so the bound lies within c^(-1/16) of
// lambda_min (c^(-1/32) on a singular value: 0.983 for r = 6), and is exact for r <= 2, where no
// squaring is needed. It errs on the side of damping early, never late.
//
// Early stop: the full bound B_4 on lambda_max(W) lies within c^(1/16) of lambda_max(W), which every
// partial bound B_m (from P_m) is at least. So once B_m c^(1/16) <= 1 / no_damping_above, the full bound
// too shows lambda_min >= no_damping_above, and the squarings stop there. With no_damping_above the
// damping threshold squared, the damping is zero either way; wherever damping acts (or is within the
// factor c^(1/16) of acting) the full bound, a smooth function of S (no start vector that could be
// orthogonal to the wanted eigenvector, no jump when eigenvalues cross), is computed: the command stays
// continuous. The price is the accuracy of the value returned after an early stop: it is still a lower
// bound of lambda_min, and at least c^(1/16) no_damping_above, but only certified within c^(-1/2^m) of
// lambda_min (c^(-1) at m = 0). Typical arm poses stop before the first squaring.
template <typename Derived>
typename Derived::Scalar smallest_eigenvalue_from_inverse(
    const Eigen::MatrixBase<Derived>& inverse,
    typename Derived::Scalar no_damping_above =
        std::numeric_limits<typename Derived::Scalar>::infinity()) noexcept {
  using Scalar = typename Derived::Scalar;
  using Square = PlainMatrix<Scalar, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime,
                             Derived::MaxRowsAtCompileTime, Derived::MaxColsAtCompileTime>;
  const Scalar trace = inverse.trace();
  if (!(trace > Scalar(0)) || !std::isfinite(trace)) return Scalar(0);
  const Eigen::Index rows = inverse.rows();
  const Scalar worst = (Scalar(1) + std::sqrt(Scalar(rows))) / Scalar(2);  // c
  Square power = inverse * (Scalar(1) / trace);
  // With P_0 = W / tr(W), f_m = tr(P_m^2) = |P_m|_F^2 and P_{m+1} = P_m^2 / f_m (trace 1 again):
  // lambda_max(P_m)^2 = f_m lambda_max(P_{m+1}). Unrolled from the bound b on the last P_m,
  // lambda_max(W) <= tr(W) sqrt(f_0 sqrt(f_1 ... sqrt(f_{m-1} b))): m square roots, no pow(). Each
  // f_m lies in [1/r, 1], so nothing under- or overflows. target is what lambda_max(P_m) must stay
  // under for lambda_min >= no_damping_above; the comparison with c^(1/2^(M-m)) (the margin c^(1/16)
  // on W, carried to P_m) is made as a 2^(M - m)-th power, so that no root of c is needed.
  const int squarings = rows <= 2 ? 0 : kInverseSquarings;
  Scalar frobenius2[kInverseSquarings];
  Scalar target = Scalar(1) / (no_damping_above * trace);
  Scalar f = power.squaredNorm();
  Scalar largest = largest_eigenvalue_bound(f, rows);
  int m = 0;
  for (; m < squarings; ++m) {
    if (power_of_two_power(target / largest, squarings - m) >= worst) break;
    frobenius2[m] = f;
    symmetric_square_scaled(power, Scalar(1) / f);
    target = target * target / f;
    f = power.squaredNorm();
    largest = largest_eigenvalue_bound(f, rows);
  }
  for (int k = m - 1; k >= 0; --k) largest = std::sqrt(frobenius2[k] * largest);
  return Scalar(1) / (trace * largest);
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

// The inverse of a symmetric 2 x 2 matrix [a b; b c] as its adjugate over det = a c - b^2 (the base
// level's x-y task: one division, no factorization). False unless a > 0 and det > 0, both finite: the
// pivots a and det / a of its L D L^T factorization, so the same matrices pass as through Cholesky.
template <typename Matrix2>
bool invert_symmetric_2x2(const Matrix2& s, Matrix2& inverse) noexcept {
  using Scalar = typename Matrix2::Scalar;
  const Scalar a = s.coeff(0, 0), b = s.coeff(1, 0), c = s.coeff(1, 1);
  const Scalar determinant = a * c - b * b;
  if (!(a > Scalar(0)) || !(determinant > Scalar(0)) || !std::isfinite(a) || !std::isfinite(determinant))
    return false;
  const Scalar reciprocal = Scalar(1) / determinant;
  inverse.coeffRef(0, 0) = c * reciprocal;
  inverse.coeffRef(1, 1) = a * reciprocal;
  inverse.coeffRef(0, 1) = inverse.coeffRef(1, 0) = -b * reciprocal;
  return true;
}

// lambda_min of a symmetric positive definite [a b; b c], exactly, as det / lambda_max with lambda_max =
// (a + c)/2 + sqrt(((a - c)/2)^2 + b^2): positive whenever det is (invert_symmetric_2x2 accepted the
// matrix), where the textbook (a + c)/2 - sqrt(...) may round to zero or below near a singularity.
template <typename Matrix2>
typename Matrix2::Scalar smallest_eigenvalue_2x2(const Matrix2& s) noexcept {
  using Scalar = typename Matrix2::Scalar;
  const Scalar a = s.coeff(0, 0), b = s.coeff(1, 0), c = s.coeff(1, 1);
  const Scalar half_difference = Scalar(0.5) * (a - c);
  return (a * c - b * b) / (Scalar(0.5) * (a + c) + std::sqrt(half_difference * half_difference + b * b));
}

// S^-1 for the Gram matrix S = A A^T; false unless S is numerically positive definite and finite.
template <typename Gram>
bool invert_gram(const Gram& gram, Gram& inverse) noexcept {
  if constexpr (Gram::RowsAtCompileTime == 2) {
    return invert_symmetric_2x2(gram, inverse);
  } else {
    const Cholesky<Gram> llt(gram);
    if (llt.ok()) llt.inverse(inverse);
    return llt.ok();
  }
}

// A lower bound of lambda_min(S) from S and its inverse: exact for two rows, the bound above otherwise.
template <typename Gram>
typename Gram::Scalar smallest_gram_eigenvalue(const Gram& gram, const Gram& inverse,
                                               typename Gram::Scalar no_damping_above) noexcept {
  if constexpr (Gram::RowsAtCompileTime == 2)
    return smallest_eigenvalue_2x2(gram);
  else
    return smallest_eigenvalue_from_inverse(inverse, no_damping_above);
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
  const bool regular = invert_gram(gram, inverse);
  outcome.sigma_min =
      regular ? std::sqrt(smallest_gram_eigenvalue(gram, inverse, threshold * threshold)) : Scalar(0);

  const Scalar damping2 = adaptive_damping_squared(outcome.sigma_min, threshold, max_damping);
  outcome.damping = std::sqrt(damping2);
  if (damping2 > Scalar(0)) {
    Gram damped = gram;
    damped.diagonal().array() += damping2;
    if (!invert_gram(damped, inverse)) return false;
  } else if (!regular) {
    return false;
  }
  // A^T W as (W A)^T: W A runs down the columns of A, which is how both are stored (the transposed
  // product would read A across its rows, one coefficient at a time).
  const PlainMatrix<Scalar, kRows, DerivedA::ColsAtCompileTime, kMaxRows, DerivedA::MaxColsAtCompileTime>
      weighted = inverse.lazyProduct(a);
  pinv = weighted.transpose();
  return true;
}

}  // namespace vamm::detail
