#pragma once
// Per-cycle energy bookkeeping of the admittance: the storage V of eq. 19, the energy the gain
// variation injected (the integral of the left side of eq. 18), the damping dissipation, the port
// energy, and whether the rate condition of eq. 22 held for the increases of M and K.
#include <algorithm>
#include <limits>

#include "vamm/admittance_state.hpp"

namespace vamm {

template <typename Scalar_>
struct LyapunovSample {
  using Scalar = Scalar_;
  Scalar storage = Scalar(0);                // V (eq. 19) at the end of the step
  Scalar gain_variation_energy = Scalar(0);  // change of V by the gain update at a fixed state
  Scalar dissipated_energy = Scalar(0);      // dt * mean(e')^T B mean(e')
  Scalar port_energy = Scalar(0);            // dt * mean(e')^T (f_ext - f_d)
  // Largest increase rates of M and K over the axes of each part, [translational, rotational], and
  // their eq. 22 bounds 2 gamma b_min and 2 gamma lambda_min(K).
  Eigen::Matrix<Scalar, 2, 1> mass_rate = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Eigen::Matrix<Scalar, 2, 1> mass_rate_bound = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Eigen::Matrix<Scalar, 2, 1> stiffness_rate = Eigen::Matrix<Scalar, 2, 1>::Zero();
  Eigen::Matrix<Scalar, 2, 1> stiffness_rate_bound = Eigen::Matrix<Scalar, 2, 1>::Zero();
  bool rate_condition_met = true;
};

template <typename Scalar_>
class LyapunovMonitor {
 public:
  using Scalar = Scalar_;

  void reset(Scalar initial_storage) noexcept {
    last_ = LyapunovSample<Scalar>{};
    last_.storage = initial_storage;
    initial_storage_ = initial_storage;
    port_energy_ = gain_variation_energy_ = dissipated_energy_ = Scalar(0);
    rate_violations_ = 0;
  }

  // Only increases are checked against eq. 22: they are what injects energy (the terms of eq. 18).
  void record(const AdmittanceGains<Scalar>& before, const AdmittanceGains<Scalar>& after, Scalar gamma,
              const Eigen::Matrix<Scalar, 2, 1>& minimum_damping, Scalar dt,
              const LyapunovSample<Scalar>& energies) noexcept {
    last_ = energies;
    const ImpedanceGains<Scalar>* parts_before[2] = {&before.translational, &before.rotational};
    const ImpedanceGains<Scalar>* parts_after[2] = {&after.translational, &after.rotational};
    bool met = true;
    for (int p = 0; p < 2; ++p) {
      const ImpedanceGains<Scalar>& b = *parts_before[p];
      const ImpedanceGains<Scalar>& a = *parts_after[p];
      last_.mass_rate(p) = std::max(Scalar(0), (a.mass - b.mass).maxCoeff()) / dt;
      last_.stiffness_rate(p) = std::max(Scalar(0), (a.stiffness - b.stiffness).maxCoeff()) / dt;
      last_.mass_rate_bound(p) = Scalar(2) * gamma * minimum_damping(p);
      last_.stiffness_rate_bound(p) = Scalar(2) * gamma * smallest_positive(b.stiffness);
      met = met && within(last_.mass_rate(p), last_.mass_rate_bound(p), a.mass.maxCoeff() / dt) &&
            within(last_.stiffness_rate(p), last_.stiffness_rate_bound(p), a.stiffness.maxCoeff() / dt);
    }
    last_.rate_condition_met = met;
    if (!met) ++rate_violations_;
    port_energy_ += energies.port_energy;
    gain_variation_energy_ += energies.gain_variation_energy;
    dissipated_energy_ += energies.dissipated_energy;
  }

  const LyapunovSample<Scalar>& last() const noexcept { return last_; }
  Scalar storage() const noexcept { return last_.storage; }
  Scalar initial_storage() const noexcept { return initial_storage_; }
  Scalar port_energy() const noexcept { return port_energy_; }
  Scalar gain_variation_energy() const noexcept { return gain_variation_energy_; }
  Scalar dissipated_energy() const noexcept { return dissipated_energy_; }
  long rate_violations() const noexcept { return rate_violations_; }

 private:
  static Scalar smallest_positive(const Vector3<Scalar>& k) noexcept {
    Scalar smallest = std::numeric_limits<Scalar>::infinity();
    for (int i = 0; i < 3; ++i)
      if (k(i) > Scalar(0)) smallest = std::min(smallest, k(i));
    return smallest == std::numeric_limits<Scalar>::infinity() ? Scalar(0) : smallest;
  }
  // A margin for the rounding of rate = (a - b) / dt, which is relative to the gains' magnitude.
  static bool within(Scalar rate, Scalar bound, Scalar magnitude_rate) noexcept {
    return rate <= bound + Scalar(64) * std::numeric_limits<Scalar>::epsilon() * (bound + magnitude_rate);
  }

  LyapunovSample<Scalar> last_;
  Scalar initial_storage_ = Scalar(0);
  Scalar port_energy_ = Scalar(0);
  Scalar gain_variation_energy_ = Scalar(0);
  Scalar dissipated_energy_ = Scalar(0);
  long rate_violations_ = 0;
};

}  // namespace vamm
