#pragma once
// Turns the fuzzer's bytes into the numbers a controller sees: mostly bounded finite values, with NaN,
// +-Inf, zero, huge and subnormal values mixed in, so that every check of bad input gets exercised.
#include <fuzzer/FuzzedDataProvider.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <string>

namespace vamm::fuzz {

// A violated invariant: report it and abort, which libFuzzer records as a crash with its input.
inline void expect(bool condition, const char* what) {
  if (condition) return;
  std::fprintf(stderr, "invariant violated: %s\n", what);
  std::abort();
}

class Input {
 public:
  Input(const std::uint8_t* data, std::size_t size) : provider_(data, size) {}

  // A finite value in [-bound, bound], or (1 time in 8) a special value.
  double number(double bound) {
    const int kind = provider_.ConsumeIntegralInRange<int>(0, 15);
    switch (kind) {
      case 0:
        return std::numeric_limits<double>::quiet_NaN();
      case 1:
        return std::numeric_limits<double>::infinity();
      case 2:
        return -std::numeric_limits<double>::infinity();
      case 3:
        return 0.0;
      case 4:
        return std::numeric_limits<double>::denorm_min();
      case 5:
        return (provider_.ConsumeBool() ? 1.0 : -1.0) * 1e300;
      default:
        return provider_.ConsumeFloatingPointInRange<double>(-bound, bound);
    }
  }

  // A finite value in [low, high], never special.
  double finite(double low, double high) { return provider_.ConsumeFloatingPointInRange<double>(low, high); }

  template <typename Derived>
  void fill(Eigen::MatrixBase<Derived>& m, double bound) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = typename Derived::Scalar(number(bound));
  }

  template <typename Derived>
  void fill_finite(Eigen::MatrixBase<Derived>& m, double bound) {
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      for (Eigen::Index i = 0; i < m.rows(); ++i) m(i, j) = typename Derived::Scalar(finite(-bound, bound));
  }

  int choice(int count) { return provider_.ConsumeIntegralInRange<int>(0, count - 1); }
  bool flag() { return provider_.ConsumeBool(); }
  bool empty() { return provider_.remaining_bytes() == 0; }
  std::string rest() { return provider_.ConsumeRemainingBytesAsString(); }

 private:
  FuzzedDataProvider provider_;
};

}  // namespace vamm::fuzz
