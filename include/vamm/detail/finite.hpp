#pragma once
// A branch-free finiteness test for the hot path. x * 0 is 0 for every finite x and NaN for Inf or NaN,
// and a sum of zeros is zero, so the sum below is 0 exactly when every coefficient is finite (a huge
// finite value times 0 is still 0: nothing overflows). It is the same test as Eigen's allFinite()
// (x - x == 0 for all coefficients), reduced by a vectorizable sum instead of an early-exit loop.
#include <Eigen/Core>

namespace vamm::detail {

template <typename Derived>
bool all_finite(const Eigen::DenseBase<Derived>& x) noexcept {
  using Scalar = typename Derived::Scalar;
  return (x.derived().array() * Scalar(0)).sum() == Scalar(0);
}

}  // namespace vamm::detail
