#pragma once
// The minimum-jerk progress s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on tau = t / T in [0, 1] (Flash and
// Hogan 1985): it starts and ends at rest with zero acceleration, so references chained from such
// segments have continuous velocity and acceleration at every joint between them.
#include <cmath>

namespace vamm::detail {

template <typename Scalar_>
struct MinimumJerk {
  Scalar_ progress = Scalar_(0);      // s in [0, 1]
  Scalar_ rate = Scalar_(0);          // ds/dt [1/s]
  Scalar_ acceleration = Scalar_(0);  // d2s/dt2 [1/s^2]
};

// Peak of ds/dtau (at tau = 1/2) and of |d2s/dtau2| (at tau = (3 -+ sqrt 3) / 6).
template <typename Scalar_>
constexpr Scalar_ kMinimumJerkPeakRate = Scalar_(1.875);
template <typename Scalar_>
constexpr Scalar_ kMinimumJerkPeakAcceleration = Scalar_(5.773502691896258);

// Before the start the progress is 0, after the end 1, both at rest; a zero duration is a step.
template <typename Scalar_>
MinimumJerk<Scalar_> minimum_jerk(Scalar_ elapsed, Scalar_ duration) noexcept {
  MinimumJerk<Scalar_> m;
  if (!(duration > Scalar_(0))) {
    m.progress = elapsed >= Scalar_(0) ? Scalar_(1) : Scalar_(0);
    return m;
  }
  if (elapsed <= Scalar_(0)) return m;
  if (elapsed >= duration) {
    m.progress = Scalar_(1);
    return m;
  }
  const Scalar_ tau = elapsed / duration;
  const Scalar_ tau2 = tau * tau;
  m.progress = tau2 * tau * (Scalar_(10) + tau * (Scalar_(-15) + Scalar_(6) * tau));
  m.rate = Scalar_(30) * tau2 * (Scalar_(1) - tau) * (Scalar_(1) - tau) / duration;
  m.acceleration =
      Scalar_(60) * tau * (Scalar_(1) - tau) * (Scalar_(1) - Scalar_(2) * tau) / (duration * duration);
  return m;
}

// The profile of a move of `amplitude` (an angle, a length) instead of 0 -> 1: progress, rate and
// acceleration scaled by it.
template <typename Scalar_>
MinimumJerk<Scalar_> scaled(MinimumJerk<Scalar_> m, Scalar_ amplitude) noexcept {
  m.progress *= amplitude;
  m.rate *= amplitude;
  m.acceleration *= amplitude;
  return m;
}

// The shortest duration over which a minimum-jerk move of the given length keeps within both bounds:
// peak speed 1.875 L / T, peak acceleration 5.774 L / T^2.
template <typename Scalar_>
Scalar_ minimum_jerk_duration(Scalar_ distance, Scalar_ max_speed, Scalar_ max_acceleration) noexcept {
  const Scalar_ length = std::abs(distance);
  const Scalar_ by_speed = kMinimumJerkPeakRate<Scalar_> * length / max_speed;
  const Scalar_ by_acceleration =
      std::sqrt(kMinimumJerkPeakAcceleration<Scalar_> * length / max_acceleration);
  return by_speed > by_acceleration ? by_speed : by_acceleration;
}

}  // namespace vamm::detail
