#pragma once
// A Cholesky factorization A = L L^T for small symmetric positive definite matrices, written as plain
// loops. Eigen::LLT works on dynamic-size blocks internally, and their products instantiate the general
// matrix kernel, which references the heap (malloc/free) even for a fixed 6 x 6 matrix; firmware links
// must not see those symbols. Sizes here are task dimensions (2, 3, 6), where the loops are also fast.
#include <Eigen/Core>
#include <cmath>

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
    const Eigen::Index n = a.rows();
    lower_ = a;
    ok_ = false;
    for (Eigen::Index j = 0; j < n; ++j) {
      Scalar pivot = lower_(j, j);
      for (Eigen::Index k = 0; k < j; ++k) pivot -= lower_(j, k) * lower_(j, k);
      if (!(pivot > Scalar(0)) || !std::isfinite(pivot)) return false;
      const Scalar diagonal = std::sqrt(pivot);
      const Scalar reciprocal = Scalar(1) / diagonal;  // one division per column, not per entry
      lower_(j, j) = diagonal;
      for (Eigen::Index i = j + 1; i < n; ++i) {
        Scalar sum = lower_(i, j);
        for (Eigen::Index k = 0; k < j; ++k) sum -= lower_(i, k) * lower_(j, k);
        lower_(i, j) = sum * reciprocal;
      }
    }
    ok_ = true;
    return true;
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
    const Eigen::Index n = lower_.rows();
    Matrix inverse_lower = lower_;  // L^-1 in its lower triangle, by forward substitution per column
    for (Eigen::Index j = 0; j < n; ++j) inverse_lower(j, j) = Scalar(1) / lower_(j, j);
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = j + 1; i < n; ++i) {
        Scalar sum = Scalar(0);
        for (Eigen::Index k = j; k < i; ++k) sum -= lower_(i, k) * inverse_lower(k, j);
        inverse_lower(i, j) = sum * inverse_lower(i, i);
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i <= j; ++i) {
        Scalar sum = Scalar(0);
        for (Eigen::Index k = j; k < n; ++k) sum += inverse_lower(k, i) * inverse_lower(k, j);
        out(i, j) = sum;
        out(j, i) = sum;
      }
    }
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
  Matrix lower_;
  bool ok_ = false;
};

}  // namespace vamm::detail
