#pragma once
// Result codes of the hot path (step, solve). The hot path never throws: it returns one of these
// and, on any error, commands zero velocity and leaves its state untouched.
#include <cstdint>

namespace vamm {

enum class Status : std::uint8_t {
  Ok = 0,
  NonFiniteInput,        // NaN or Inf in an input
  InvalidTimeStep,       // dt <= 0, or not finite
  InvalidConfiguration,  // the object was built from a configuration that failed validation
  NumericalFailure,      // a factorization failed (matrix not positive definite)
};

constexpr bool ok(Status status) noexcept { return status == Status::Ok; }

constexpr const char* to_string(Status status) noexcept {
  switch (status) {
    case Status::Ok:
      return "ok";
    case Status::NonFiniteInput:
      return "non-finite input";
    case Status::InvalidTimeStep:
      return "invalid time step";
    case Status::InvalidConfiguration:
      return "invalid configuration";
    case Status::NumericalFailure:
      return "numerical failure";
  }
  return "unknown";
}

}  // namespace vamm
