#pragma once
// A Cholesky factorization of small symmetric positive definite matrices, in its square-root-free form
// A = L D L^T (L unit lower triangular, D diagonal and positive), written as loops over index ranges
// (straight-line code for fixed sizes). Eigen::LLT works on dynamic-size blocks internally, and their
// products instantiate the general matrix kernel, which references the heap (malloc/free) even for a
// fixed 6 x 6 matrix; firmware links must not see those symbols. Sizes here are task dimensions (2, 3,
// 6), where scalar code is also fast.
//
// Why L D L^T: each column of a factorization waits for the one before, and in L L^T that wait is a
// square root and then a division; here it is one division, and the inverse and the solves need no
// further divisions at all (they reuse 1 / d_j). Same pivots, same accuracy for positive definite A:
// L L^T's factor is L D^(1/2), which lower() still returns.
#include <Eigen/Core>
#include <cmath>

#include "vamm/detail/static_for.hpp"

namespace vamm::detail {

template <typename Matrix_>
class Cholesky {
 public:
  using Matrix = Matrix_;
  using Scalar = typename Matrix::Scalar;

  Cholesky() = default;
  template <typename Derived>
  explicit Cholesky(const Eigen::MatrixBase<Derived>& a) noexcept {
    compute(a);
  }

  // Factors the lower triangle of a. Returns false (and keeps ok() false) when a is not numerically
  // positive definite or not finite.
  template <typename Derived>
  bool compute(const Eigen::MatrixBase<Derived>& a) noexcept {
    factor_ = a;
    if constexpr (!kFixedSize) {
      reciprocal_.resize(factor_.rows());
      scaled_row_.resize(factor_.rows());
    }
    ok_ = all_of_range(first(), size(), [&](auto j) { return factor_column(j); });
    return ok_;
  }

  bool ok() const noexcept { return ok_; }

  // b <- A^-1 b, column by column: forward substitution with L, the pivots, back substitution with L^T.
  template <typename Derived>
  void solve_in_place(Eigen::MatrixBase<Derived>& b) const noexcept {
    const Eigen::Index n = factor_.rows();
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
      for (Eigen::Index i = 0; i < n; ++i) {
        Scalar sum = b(i, c);
        for (Eigen::Index k = 0; k < i; ++k) sum -= factor_(i, k) * b(k, c);
        b(i, c) = sum;
      }
      for (Eigen::Index i = n - 1; i >= 0; --i) {
        Scalar sum = b(i, c) * reciprocal_(i);
        for (Eigen::Index k = i + 1; k < n; ++k) sum -= factor_(k, i) * b(k, c);
        b(i, c) = sum;
      }
    }
  }

  // A^-1 = L^-T D^-1 L^-1, formed from the triangular inverse: about n^3/3 multiply-adds and no
  // division; exactly symmetric.
  template <typename Derived>
  void inverse(Eigen::MatrixBase<Derived>& out) const noexcept {
    Matrix inverse_lower;  // L^-1 (unit lower triangular), below its diagonal only
    if constexpr (!kFixedSize) inverse_lower.resize(factor_.rows(), factor_.cols());
    // Column j of L^-1 below its diagonal, by forward substitution; its diagonal is 1.
    for_range(first(), size(), [&](auto j) {
      inverse_lower.coeffRef(j, j) = Scalar(1);
      for_range(successor(j), size(), [&](auto i) {
        Scalar sum = -factor_.coeff(i, j);
        for_range(successor(j), i, [&](auto k) { sum -= factor_.coeff(i, k) * inverse_lower.coeff(k, j); });
        inverse_lower.coeffRef(i, j) = sum;
      });
    });
    // (L^-T D^-1 L^-1)(i, j) for i <= j: L^-1 is lower triangular, so only its rows k >= j contribute;
    // D^-1 scales column j once.
    Vector scaled_column;
    if constexpr (!kFixedSize) scaled_column.resize(factor_.rows());
    for_range(first(), size(), [&](auto j) {
      for_range(j, size(), [&](auto k) {
        scaled_column.coeffRef(k) = reciprocal_.coeff(k) * inverse_lower.coeff(k, j);
      });
      for_range(first(), successor(j), [&](auto i) {
        Scalar sum = Scalar(0);
        for_range(j, size(), [&](auto k) { sum += inverse_lower.coeff(k, i) * scaled_column.coeff(k); });
        out.coeffRef(i, j) = sum;
        out.coeffRef(j, i) = sum;
      });
    });
  }

  template <typename Derived>
  typename Derived::PlainObject solve(const Eigen::MatrixBase<Derived>& b) const noexcept {
    typename Derived::PlainObject x = b;
    solve_in_place(x);
    return x;
  }

  // log det A = sum_j log d_j, after a successful compute(): finite even where det A under- or
  // overflows.
  Scalar log_determinant() const noexcept {
    Scalar sum = Scalar(0);
    for (Eigen::Index j = 0; j < factor_.rows(); ++j) sum += std::log(factor_.coeff(j, j));
    return sum;
  }

  // The Cholesky factor L D^(1/2) of A = (L D^(1/2)) (L D^(1/2))^T, valid in its lower triangle after a
  // successful compute(); formed on each call (square roots), for inspection rather than the hot path.
  Matrix lower() const noexcept {
    Matrix lower = factor_;
    for (Eigen::Index j = 0; j < factor_.cols(); ++j) {
      const Scalar root = std::sqrt(factor_(j, j));
      lower(j, j) = root;
      for (Eigen::Index i = j + 1; i < factor_.rows(); ++i) lower(i, j) = factor_(i, j) * root;
    }
    return lower;
  }

 private:
  // Index ranges (static_for.hpp): for fixed sizes every index is a compile-time constant and the
  // kernels below are straight-line code, about a third of the loops' instructions for the 6 x 6 of the
  // EE task. Coefficients are read with coeff() and written with coeffRef(): operator() given an
  // std::integral_constant would pick Eigen's indexed-view overload instead of the scalar one.
  static constexpr int kSize = Matrix::RowsAtCompileTime;
  static constexpr bool kFixedSize = kSize != Eigen::Dynamic;
  using Vector = Eigen::Matrix<Scalar, kSize, 1, Eigen::ColMajor, Matrix::MaxRowsAtCompileTime, 1>;

  auto first() const noexcept {
    if constexpr (kFixedSize)
      return Fixed<0>{};
    else
      return Eigen::Index(0);
  }
  auto size() const noexcept {
    if constexpr (kFixedSize)
      return Fixed<kSize>{};
    else
      return factor_.rows();
  }

  // Column j of L and the pivot d_j (column j of factor_ holds A's, the columns before it L's below the
  // diagonal and D on it). d_j = a_jj - sum_k L_jk^2 d_k and L_ij = (a_ij - sum_k L_ik d_k L_jk) / d_j,
  // with d_k L_jk formed once per row j. False when the pivot is not positive and finite: A is not
  // numerically positive definite.
  template <typename Index>
  bool factor_column(Index j) noexcept {
    Scalar pivot = factor_.coeff(j, j);
    for_range(first(), j, [&](auto k) {
      scaled_row_.coeffRef(k) = factor_.coeff(k, k) * factor_.coeff(j, k);
      pivot -= scaled_row_.coeff(k) * factor_.coeff(j, k);
    });
    if (!(pivot > Scalar(0)) || !std::isfinite(pivot)) return false;
    const Scalar reciprocal = Scalar(1) / pivot;  // the column's one division
    factor_.coeffRef(j, j) = pivot;
    reciprocal_.coeffRef(j) = reciprocal;
    for_range(successor(j), size(), [&](auto i) {
      Scalar sum = factor_.coeff(i, j);
      for_range(first(), j, [&](auto k) { sum -= factor_.coeff(i, k) * scaled_row_.coeff(k); });
      factor_.coeffRef(i, j) = sum * reciprocal;
    });
    return true;
  }

  Matrix factor_;      // L below the diagonal, D on it
  Vector reciprocal_;  // 1 / d_j
  Vector scaled_row_;  // d_k L_jk of the row being factored, k < j
  bool ok_ = false;
};

}  // namespace vamm::detail
