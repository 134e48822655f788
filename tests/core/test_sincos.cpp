#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vamm/detail/sincos.hpp"

namespace {

// Where long double is wider than double (x86, aarch64), its sin and cos are the reference for the
// exact value; elsewhere libm's double result, itself within about half an ulp, with that half added.
constexpr bool kWideReference = std::numeric_limits<long double>::digits > std::numeric_limits<double>::digits;
constexpr double kUlpBound = kWideReference ? 1.1 : 1.6;

double ulps(double value, long double reference) {
  const double rounded = static_cast<double>(reference);
  const double ulp = std::nextafter(std::abs(rounded), std::numeric_limits<double>::infinity()) - std::abs(rounded);
  return static_cast<double>(std::abs(static_cast<long double>(value) - reference) / ulp);
}

long double reference_sin(double x) { return kWideReference ? std::sin(static_cast<long double>(x)) : std::sin(x); }
long double reference_cos(double x) { return kWideReference ? std::cos(static_cast<long double>(x)) : std::cos(x); }

std::vector<double> test_angles() {
  std::vector<double> angles;
  for (int i = -60000; i <= 60000; ++i) angles.push_back(i * 1e-3 * 1.7);  // the joint range, densely
  for (int k = -2000; k <= 2000; ++k) {  // around the multiples of pi/2, where r is tiny
    const double x = k * 1.5707963267948966;
    angles.push_back(x);
    angles.push_back(std::nextafter(x, 1e9));
    angles.push_back(std::nextafter(x, -1e9));
  }
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> wide(-vamm::detail::kFastSincosLimit, vamm::detail::kFastSincosLimit);
  for (int i = 0; i < 20000; ++i) angles.push_back(wide(generator));
  for (double tiny : {1e-300, 1e-20, 1e-9, 4.9e-324}) {
    angles.push_back(tiny);
    angles.push_back(-tiny);
  }
  return angles;
}

}  // namespace

TEST_CASE("sincos is within 1.1 ulp of the exact sine and cosine over the joint range and beyond") {
  double worst_sin = 0.0, worst_cos = 0.0;
  for (double x : test_angles()) {
    const vamm::detail::SinCos<double> result = vamm::detail::sincos(x);
    worst_sin = std::max(worst_sin, ulps(result.sin, reference_sin(x)));
    worst_cos = std::max(worst_cos, ulps(result.cos, reference_cos(x)));
  }
  INFO("worst sin " << worst_sin << " ulp, worst cos " << worst_cos << " ulp");
  CHECK(worst_sin <= kUlpBound);
  CHECK(worst_cos <= kUlpBound);
}

TEST_CASE("sincos keeps sin^2 + cos^2 = 1 and the symmetries exactly") {
  const double eps = std::numeric_limits<double>::epsilon();
  for (double x : test_angles()) {
    const vamm::detail::SinCos<double> plus = vamm::detail::sincos(x);
    const vamm::detail::SinCos<double> minus = vamm::detail::sincos(-x);
    REQUIRE(std::abs(plus.sin * plus.sin + plus.cos * plus.cos - 1.0) <= 4.0 * eps);
    REQUIRE(minus.sin == -plus.sin);
    REQUIRE(minus.cos == plus.cos);
  }
  const vamm::detail::SinCos<double> zero = vamm::detail::sincos(0.0);
  CHECK(zero.sin == 0.0);
  CHECK(zero.cos == 1.0);
}

TEST_CASE("sincos falls back to libm beyond its range, for inf and NaN, and for float") {
  for (double x : {vamm::detail::kFastSincosLimit, -2e5, 1e6, 1e300, -1e300}) {
    const vamm::detail::SinCos<double> result = vamm::detail::sincos(x);
    CHECK(result.sin == std::sin(x));
    CHECK(result.cos == std::cos(x));
  }
  for (double x : {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()}) {
    const vamm::detail::SinCos<double> result = vamm::detail::sincos(x);
    CHECK(std::isnan(result.sin));
    CHECK(std::isnan(result.cos));
  }
  for (float x : {0.3f, -2.5f, 40.0f}) {
    const vamm::detail::SinCos<float> result = vamm::detail::sincos(x);
    CHECK(result.sin == std::sin(x));
    CHECK(result.cos == std::cos(x));
  }
}
