// Prioritized resolution (eq. 5, 6) on arbitrary Jacobians, task velocities, damping settings, velocity
// bounds and limit handling (scaling or saturation in the null space): a command is either finite and
// within the velocity limits and bounds, or zero with an error status; bad bounds are refused with the
// status that names why, and leave the bounds in force as they were.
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
  if (input.flag()) config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  return config;
}

using Velocity = Eigen::Matrix<double, kInputs, 1>;

// Arbitrary bounds into the resolution: NaN must be refused as NonFiniteInput, a bound that excludes
// v = 0 as InvalidConfiguration, each leaving the bounds as they were; good ones are intersected with
// the limits.
void set_bounds(vamm::fuzz::Input& input, Resolution& resolution, const Velocity& limits) {
  using vamm::fuzz::expect;
  Velocity lower, upper;
  for (int i = 0; i < kInputs; ++i) {
    lower(i) = input.number(5.0);
    upper(i) = input.number(5.0);
  }
  const Velocity lower_before = resolution.lower_bounds(), upper_before = resolution.upper_bounds();
  const vamm::Status status = resolution.set_velocity_bounds(lower, upper);
  if (lower.hasNaN() || upper.hasNaN()) {
    expect(status == vamm::Status::NonFiniteInput, "NaN bounds must say so");
  } else if ((lower.array() > 0.0).any() || (upper.array() < 0.0).any()) {
    expect(status == vamm::Status::InvalidConfiguration, "bounds that exclude v = 0 must be refused");
  } else {
    expect(vamm::ok(status), "good bounds refused");
    expect(resolution.lower_bounds() == lower.cwiseMax(-limits), "lower bounds not intersected with -limits");
    expect(resolution.upper_bounds() == upper.cwiseMin(limits), "upper bounds not intersected with limits");
    return;
  }
  expect(resolution.lower_bounds() == lower_before && resolution.upper_bounds() == upper_before,
         "refused bounds changed the bounds in force");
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
    if (input.flag()) set_bounds(input, resolution, config.velocity_limits);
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
      // The same rounding allowance, relative to the bounds (infinite bounds bound nothing).
      const Velocity& lower = resolution.lower_bounds();
      const Velocity& upper = resolution.upper_bounds();
      expect((velocity.array() >= lower.array() - 1e-12 * (1.0 + lower.array().abs())).all() &&
                 (velocity.array() <= upper.array() + 1e-12 * (1.0 + upper.array().abs())).all(),
             "command beyond the velocity bounds");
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
