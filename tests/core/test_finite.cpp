// The hot path's finiteness test against the definition: every coefficient is neither Inf nor NaN.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "vamm/detail/finite.hpp"

TEST_CASE("all_finite agrees with std::isfinite on every coefficient, huge finite values included") {
  const double values[] = {0.0,
                           -0.0,
                           1.0,
                           -1e300,
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::denorm_min(),
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN()};
  for (double x : values) {
    for (int at = 0; at < 11; ++at) {
      Eigen::Matrix<double, 11, 1> v = Eigen::Matrix<double, 11, 1>::Constant(std::numeric_limits<double>::max());
      v(at) = x;
      bool expected = true;
      for (int i = 0; i < v.size(); ++i) expected = expected && std::isfinite(v(i));
      CHECK(vamm::detail::all_finite(v) == expected);
      const Eigen::Matrix<double, 6, 11> m = Eigen::Matrix<double, 6, 11>::Ones() * x;
      CHECK(vamm::detail::all_finite(m) == std::isfinite(x));
    }
  }
}
