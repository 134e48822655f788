// Prioritized resolution (eq. 5, 6) on arbitrary Jacobians, task velocities and damping settings: a
// command is either finite and within the velocity limits, or zero with an error status.
#include <limits>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "vamm/redundancy.hpp"

namespace {

constexpr int kInputs = 11;  // mecanum wheels + Gen3 joints
using Resolution = vamm::PrioritizedResolution<double, kInputs>;

Resolution::Config config_from(vamm::fuzz::Input& input) {
  Resolution::Config config;
  if (input.flag()) config.ee_damping = {input.number(0.1), input.number(0.1)};
  if (input.flag()) config.base_damping = {input.number(0.1), input.number(0.1)};
  if (input.flag()) {
    for (int i = 0; i < kInputs; ++i) config.velocity_limits(i) = input.flag() ? input.number(10.0) : 2.0;
  }
  return config;
}

// Damping that can act on Jacobians of this input range (entries up to 2): a threshold far below the
// round-off of a singular value (e.g. a subnormal one) never switches the damping on, so a singular level
// then fails as documented for threshold = 0.
bool damps(const vamm::AdaptiveDamping<double>& damping) {
  return damping.threshold >= 1e-6 && damping.max_damping >= 1e-6;
}

bool all_finite_or_limits_infinite(const Eigen::Matrix<double, kInputs, 1>& limits) {
  return (limits.array() > 0.0).all();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using vamm::fuzz::expect;
  vamm::fuzz::Input input(data, size);
  const Resolution::Config config = config_from(input);
  const bool valid = config.validate().valid();
  if (!valid) {
    bool threw = false;
    try {
      Resolution rejected(config);
    } catch (const vamm::Error&) {
      threw = true;
    }
    expect(threw, "an invalid configuration must throw vamm::Error");
    return 0;
  }
  expect(all_finite_or_limits_infinite(config.velocity_limits), "validated limits are positive");
  Resolution resolution(config);

  while (!input.empty()) {
    Eigen::Matrix<double, 6, kInputs> jacobian;
    Eigen::Matrix<double, 2, kInputs> base_jacobian;
    Eigen::Matrix<double, 6, 1> ee_velocity;
    Eigen::Matrix<double, 2, 1> base_velocity;
    const bool clean = input.flag();
    if (clean) {
      input.fill_finite(jacobian, 2.0);
      input.fill_finite(base_jacobian, 0.1);
      input.fill_finite(ee_velocity, 1.0);
      input.fill_finite(base_velocity, 1.0);
    } else {
      input.fill(jacobian, 2.0);
      input.fill(base_jacobian, 0.1);
      input.fill(ee_velocity, 1.0);
      input.fill(base_velocity, 1.0);
    }
    const bool finite = jacobian.allFinite() && base_jacobian.allFinite() && ee_velocity.allFinite() &&
                        base_velocity.allFinite();
    const vamm::Status status = resolution.solve(jacobian, base_jacobian, ee_velocity, base_velocity);
    const auto& velocity = resolution.result().velocity;
    if (vamm::ok(status)) {
      expect(finite, "non-finite input accepted");
      expect(velocity.allFinite(), "non-finite command");
      // The limiter subtracts contributions from their sum, which leaves a rounding residue (1e-20 rad/s
      // for this input range): limits below 1e-12 are not meaningful and are checked only to that level.
      expect((velocity.array().abs() <= config.velocity_limits.array() * (1.0 + 1e-12) + 1e-12).all(),
             "command beyond the velocity limits");
    } else {
      expect(velocity.isZero(0.0), "an error must command zero velocity");
      if (!finite) expect(status == vamm::Status::NonFiniteInput, "non-finite input must say so");
    }
    // Damping on both levels makes every bounded, finite problem solvable (for a damping whose square
    // does not underflow: a subnormal lambda_max is accepted by validation but damps nothing).
    if (clean && damps(config.ee_damping) && damps(config.base_damping))
      expect(vamm::ok(status), "a damped, finite problem failed");
  }
  return 0;
}
