#pragma once
// A Cholesky factorization A = L L^T for small symmetric positive definite matrices, written as loops
// over index ranges (straight-line code for fixed sizes). Eigen::LLT works on dynamic-size blocks
// internally, and their products instantiate the general matrix kernel, which references the heap
// (malloc/free) even for a fixed 6 x 6 matrix; firmware links must not see those symbols. Sizes here
// are task dimensions (2, 3, 6), where scalar code is also fast.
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
    lower_ = a;
    ok_ = all_of_range(first(), size(), [&](auto j) { return factor_column(j); });
    return ok_;
  }

  bool ok() const noexcept { return ok_; }

  // b <- A^-1 b, column by column: forward substitution with L, then back substitution with L^T.
  template <typename Derived>
  void solve_in_place(Eigen::MatrixBase<Derived>& b) const noexcept {
    const Eigen::Index n = lower_.rows();
    for (Eigen::Index c = 0; c < b.cols(); ++c) {
      for (Eigen::Index i = 0; i < n; ++i) {
        Scalar sum = b(i, c);
        for (Eigen::Index k = 0; k < i; ++k) sum -= lower_(i, k) * b(k, c);
        b(i, c) = sum / lower_(i, i);
      }
      for (Eigen::Index i = n - 1; i >= 0; --i) {
        Scalar sum = b(i, c);
        for (Eigen::Index k = i + 1; k < n; ++k) sum -= lower_(k, i) * b(k, c);
        b(i, c) = sum / lower_(i, i);
      }
    }
  }

  // A^-1 = L^-T L^-1, formed from the triangular inverse: about n^3/3 multiply-adds and n divisions,
  // against n^3 and n^2 divisions for solve_in_place on the identity; exactly symmetric.
  template <typename Derived>
  void inverse(Eigen::MatrixBase<Derived>& out) const noexcept {
    Matrix inverse_lower;  // L^-1, in its lower triangle only
    if constexpr (!kFixedSize) inverse_lower.resize(lower_.rows(), lower_.cols());
    for_range(first(), size(),
              [&](auto j) { inverse_lower.coeffRef(j, j) = Scalar(1) / lower_.coeff(j, j); });
    // Column j of L^-1 below its diagonal, by forward substitution.
    for_range(first(), size(), [&](auto j) {
      for_range(successor(j), size(), [&](auto i) {
        Scalar sum = Scalar(0);
        for_range(j, i, [&](auto k) { sum -= lower_.coeff(i, k) * inverse_lower.coeff(k, j); });
        inverse_lower.coeffRef(i, j) = sum * inverse_lower.coeff(i, i);
      });
    });
    // (L^-T L^-1)(i, j) for i <= j: L^-1 is lower triangular, so only its rows k >= j contribute.
    for_range(first(), size(), [&](auto j) {
      for_range(first(), successor(j), [&](auto i) {
        Scalar sum = Scalar(0);
        for_range(j, size(), [&](auto k) { sum += inverse_lower.coeff(k, i) * inverse_lower.coeff(k, j); });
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

  // L, valid in its lower triangle after a successful compute().
  const Matrix& lower() const noexcept { return lower_; }

 private:
  // Index ranges (static_for.hpp): for fixed sizes every index is a compile-time constant and the
  // kernels below are straight-line code, about a third of the loops' instructions for the 6 x 6 of the
  // EE task. Coefficients are read with coeff() and written with coeffRef(): operator() given an
  // std::integral_constant would pick Eigen's indexed-view overload instead of the scalar one.
  static constexpr int kSize = Matrix::RowsAtCompileTime;
  static constexpr bool kFixedSize = kSize != Eigen::Dynamic;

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
      return lower_.rows();
  }

  // Column j of L (column j of lower_ holds A's, the columns before it L's). False when the pivot is
  // not positive and finite: A is not numerically positive definite.
  template <typename Index>
  bool factor_column(Index j) noexcept {
    Scalar pivot = lower_.coeff(j, j);
    for_range(first(), j, [&](auto k) { pivot -= lower_.coeff(j, k) * lower_.coeff(j, k); });
    if (!(pivot > Scalar(0)) || !std::isfinite(pivot)) return false;
    const Scalar diagonal = std::sqrt(pivot);
    const Scalar reciprocal = Scalar(1) / diagonal;  // one division per column, not per entry
    lower_.coeffRef(j, j) = diagonal;
    for_range(successor(j), size(), [&](auto i) {
      Scalar sum = lower_.coeff(i, j);
      for_range(first(), j, [&](auto k) { sum -= lower_.coeff(i, k) * lower_.coeff(j, k); });
      lower_.coeffRef(i, j) = sum * reciprocal;
    });
    return true;
  }

  Matrix lower_;
  bool ok_ = false;
};

}  // namespace vamm::detail
