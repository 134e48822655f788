#pragma once
// Configuration errors. Validation is a function returning a Validation, usable without exceptions
// (firmware builds with -fno-exceptions); where exceptions exist, constructors turn a failed
// Validation into vamm::Error (a std::invalid_argument, so Python sees ValueError).
#include <cmath>

#if defined(__cpp_exceptions)
#include <stdexcept>
#include <string>
#endif

namespace vamm {

// The outcome of validating a configuration: empty when valid, otherwise the offending field,
// its value and what is wrong with it. Holds only string literals, so it never allocates.
struct Validation {
  const char* field = nullptr;
  const char* reason = nullptr;
  double value = 0.0;

  constexpr bool valid() const noexcept { return field == nullptr; }
  constexpr explicit operator bool() const noexcept { return valid(); }

  static constexpr Validation failure(const char* field_name, double bad_value, const char* why) noexcept {
    return Validation{field_name, why, bad_value};
  }
};

namespace detail {

// The commonest validation test: finite and strictly positive (NaN fails it, as every comparison does).
template <typename Scalar>
bool finite_positive(Scalar value) noexcept {
  return std::isfinite(value) && value > Scalar(0);
}

}  // namespace detail

#if defined(__cpp_exceptions)
class Error : public std::invalid_argument {
 public:
  explicit Error(const std::string& message) : std::invalid_argument("vamm: " + message) {}
  explicit Error(const Validation& v)
      : Error(std::string(v.field) + " = " + format_value(v.value) + ": " + v.reason) {}

 private:
  static std::string format_value(double value) {
    std::string text = std::to_string(value);
    while (text.size() > 1 && text.back() == '0') text.pop_back();
    if (!text.empty() && text.back() == '.') text.pop_back();
    return text;
  }
};
#endif

// Called by constructors: throws where exceptions exist; otherwise the object keeps the failed
// Validation and its hot path answers Status::InvalidConfiguration (never silently skipped).
inline void require(const Validation& v) {
#if defined(__cpp_exceptions)
  if (!v.valid()) throw Error(v);
#else
  (void)v;
#endif
}

}  // namespace vamm
