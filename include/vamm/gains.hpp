#pragma once
// Gain laws of the admittance, as interchangeable policies (Sec. 3.2). Each law provides
//   using Scalar; using Parameters;
//   explicit Law(const Parameters&);  Validation validate() const noexcept;  void reset() noexcept;
//   const AdmittanceGains<Scalar>& gains() const noexcept;
//   void adapt(const Wrench<Scalar>& drive, const AdmittanceError<Scalar>& error, Scalar dt) noexcept;
//   void absorb_dissipation(Scalar energy) noexcept;
//   Scalar gamma() const noexcept;  Scalar minimum_damping(int part) const noexcept;  (eq. 22 monitor)
// adapt() sets the gains of the coming step from the drive wrench f_ext - f_d and the state at its
// start; absorb_dissipation() receives the energy the damping dissipated during that step.
#include <algorithm>
#include <cmath>

#include "vamm/admittance_state.hpp"
#include "vamm/error.hpp"
#include "vamm/pose.hpp"

namespace vamm {

// Table 2 of the paper.
template <typename S>
AdmittanceGains<S> paper_nominal_gains() noexcept {
  AdmittanceGains<S> g;
  g.translational.mass = Vector3<S>(S(400), S(400), S(300));
  g.translational.damping = Vector3<S>(S(800), S(800), S(600));
  g.translational.stiffness = Vector3<S>(S(1600), S(1600), S(1200));
  g.rotational.mass = Vector3<S>::Constant(S(3));
  g.rotational.damping = Vector3<S>::Constant(S(5));
  g.rotational.stiffness = Vector3<S>::Constant(S(10));
  return g;
}

template <typename Scalar_>
class FixedGains {
 public:
  using Scalar = Scalar_;
  using Parameters = AdmittanceGains<Scalar>;

  explicit FixedGains(const Parameters& parameters = paper_nominal_gains<Scalar>()) noexcept
      : gains_(parameters) {}

  Validation validate() const noexcept { return vamm::validate(gains_); }
  void reset() noexcept {}
  const AdmittanceGains<Scalar>& gains() const noexcept { return gains_; }
  void adapt(const Wrench<Scalar>&, const AdmittanceError<Scalar>&, Scalar) noexcept {}
  void absorb_dissipation(Scalar) noexcept {}
  Scalar gamma() const noexcept { return Scalar(0.5); }
  Scalar minimum_damping(int part) const noexcept {
    return (part == 0 ? gains_.translational : gains_.rotational).damping.minCoeff();
  }

 private:
  AdmittanceGains<Scalar> gains_;
};

// The weights of eq. 13 and 15-16 for one part (force for the translational part, torque for the
// rotational one).
template <typename Scalar_>
struct VariableShaping {
  using Scalar = Scalar_;
  Scalar xi = Scalar(80);      // eq. 13, in N^2 (or (N m)^2)
  Scalar beta1 = Scalar(100);  // eq. 15, weight of alpha |velocity|
  Scalar beta2 = Scalar(50);   // eq. 15, weight of |force|
  Scalar b_min = Scalar(100);  // eq. 16, damping floor per axis
};

template <typename Scalar_>
struct VariableParameters {
  using Scalar = Scalar_;
  AdmittanceGains<Scalar> nominal = paper_nominal_gains<Scalar>();  // K0, B0, M0
  VariableShaping<Scalar> translational;
  VariableShaping<Scalar> rotational{Scalar(1), Scalar(50), Scalar(30), Scalar(1)};
  // eq. 22: increases of M and K are limited to 2 gamma b_min and 2 gamma lambda_min(K) per second.
  Scalar gamma = Scalar(0.5);
  // First-order filter of alpha (the remark under eq. 22). 20 ms removes the noise of a joint-torque
  // wrench estimate at 1 kHz without making the response to contact noticeably late.
  Scalar alpha_time_constant = Scalar(0.02);
};

// Sec. 4.3: xi = 80, beta1 = 100, beta2 = 50, b_min = 100 for position; xi = 1, beta1 = 50,
// beta2 = 30, b_min = 1 for orientation; Table 2 as the nominal gains.
template <typename S>
VariableParameters<S> paper_variable_parameters() noexcept {
  return VariableParameters<S>{};
}

namespace detail {

inline const char* field(int part, const char* translational, const char* rotational) noexcept {
  return part == 0 ? translational : rotational;
}

template <typename S>
Validation validate_shaping(const VariableShaping<S>& s, const ImpedanceGains<S>& nominal,
                            int part) noexcept {
  if (!(s.xi > S(0)) || !std::isfinite(s.xi))
    return Validation::failure(field(part, "translational.xi", "rotational.xi"), double(s.xi), "must be > 0");
  if (!(s.beta1 >= S(0)) || !std::isfinite(s.beta1))
    return Validation::failure(field(part, "translational.beta1", "rotational.beta1"), double(s.beta1),
                               "must be >= 0");
  if (!(s.beta2 >= S(0)) || !std::isfinite(s.beta2))
    return Validation::failure(field(part, "translational.beta2", "rotational.beta2"), double(s.beta2),
                               "must be >= 0");
  if (!(s.b_min > S(0)) || !std::isfinite(s.b_min))
    return Validation::failure(field(part, "translational.b_min", "rotational.b_min"), double(s.b_min),
                               "must be > 0");
  for (int i = 0; i < 3; ++i) {
    if (!(nominal.damping(i) >= s.b_min))
      return Validation::failure(field(part, "translational.damping", "rotational.damping"),
                                 double(nominal.damping(i)), "must be >= b_min");
  }
  return Validation{};
}

// The smallest stiffness among the axes that have one (K0_i > 0): eq. 22's lambda_min(K) taken over
// those axes, because an axis without reference stiffness would otherwise freeze the others.
template <typename S>
S smallest_active_stiffness(const Vector3<S>& k, const Vector3<S>& k0) noexcept {
  S smallest = S(0);
  bool found = false;
  for (int i = 0; i < 3; ++i) {
    if (k0(i) > S(0) && (!found || k(i) < smallest)) {
      smallest = k(i);
      found = true;
    }
  }
  return smallest;
}

}  // namespace detail

// The paper's variable law: alpha (eq. 13), K = (1 - alpha) K0 (eq. 14), damping (eq. 15-16), M/B
// constant (eq. 17), with alpha filtered and the increases of M and K rate-limited by eq. 22. Only
// increases inject energy (the terms of eq. 18 are negative while M and K fall), so decreases are
// applied at once.
template <typename Scalar_>
class VariableGains {
 public:
  using Scalar = Scalar_;
  using Parameters = VariableParameters<Scalar>;

  explicit VariableGains(const Parameters& parameters = paper_variable_parameters<Scalar>()) noexcept
      : parameters_(parameters) {
    reset();
  }

  Validation validate() const noexcept {
    const Validation g = vamm::validate(parameters_.nominal);
    if (!g) return g;
    const Validation t =
        detail::validate_shaping(parameters_.translational, parameters_.nominal.translational, 0);
    if (!t) return t;
    const Validation r = detail::validate_shaping(parameters_.rotational, parameters_.nominal.rotational, 1);
    if (!r) return r;
    if (!(parameters_.gamma >= Scalar(0) && parameters_.gamma < Scalar(1)))
      return Validation::failure("gamma", double(parameters_.gamma), "must be in [0, 1) (Assumption 4)");
    if (!(parameters_.alpha_time_constant >= Scalar(0)) || !std::isfinite(parameters_.alpha_time_constant))
      return Validation::failure("alpha_time_constant", double(parameters_.alpha_time_constant),
                                 "must be >= 0");
    return Validation{};
  }

  void reset() noexcept {
    gains_ = parameters_.nominal;
    compliance_ = Eigen::Matrix<Scalar, 2, 1>::Ones();
  }

  const AdmittanceGains<Scalar>& gains() const noexcept { return gains_; }
  const Parameters& parameters() const noexcept { return parameters_; }
  // The filtered alpha of eq. 13, [translational, rotational].
  Eigen::Matrix<Scalar, 2, 1> alpha() const noexcept {
    return Eigen::Matrix<Scalar, 2, 1>::Ones() - compliance_;
  }
  Scalar gamma() const noexcept { return parameters_.gamma; }
  Scalar minimum_damping(int part) const noexcept {
    return part == 0 ? parameters_.translational.b_min : parameters_.rotational.b_min;
  }

  void adapt(const Wrench<Scalar>& drive, const AdmittanceError<Scalar>& error, Scalar dt) noexcept {
    // The alpha filter is discretized exactly, so its time constant does not depend on dt. Its blend
    // factor is recomputed only when dt changes (a fixed-rate loop pays one expm1, not one per cycle).
    if (dt != blend_dt_) {
      blend_ = parameters_.alpha_time_constant > Scalar(0)
                   ? -std::expm1(-dt / parameters_.alpha_time_constant)
                   : Scalar(1);
      blend_dt_ = dt;
    }
    adapt_part(drive.template head<3>(), error.twist.template head<3>(), parameters_.nominal.translational,
               parameters_.translational, blend_, dt, compliance_(0), gains_.translational);
    adapt_part(drive.template tail<3>(), error.twist.template tail<3>(), parameters_.nominal.rotational,
               parameters_.rotational, blend_, dt, compliance_(1), gains_.rotational);
  }

  void absorb_dissipation(Scalar) noexcept {}

 private:
  // velocity is the rate of the compliant frame relative to the reference: the damping of eq. 10 acts
  // on it, and with the paper's static reference (Sec. 4.3) it is the p' of eq. 15. Using it keeps a
  // fast planned reference from lowering the damping without any interaction.
  template <typename DF, typename DV>
  void adapt_part(const Eigen::MatrixBase<DF>& force, const Eigen::MatrixBase<DV>& velocity,
                  const ImpedanceGains<Scalar>& nominal, const VariableShaping<Scalar>& shaping, Scalar blend,
                  Scalar dt, Scalar& compliance, ImpedanceGains<Scalar>& g) const noexcept {
    // 1 - alpha of eq. 13, computed as xi / (xi + f^T f) so that it stays > 0 for every finite force:
    // K never reaches 0 and can always climb back under eq. 22.
    const Scalar f2 = force.squaredNorm();
    compliance += blend * (shaping.xi / (shaping.xi + f2) - compliance);
    const Scalar alpha = Scalar(1) - compliance;

    const Vector3<Scalar> stiffness_target = compliance * nominal.stiffness;  // eq. 14
    const Vector3<Scalar> candidate =                                         // eq. 15
        nominal.damping - (alpha * shaping.beta1 * velocity.cwiseAbs() + shaping.beta2 * force.cwiseAbs());
    g.damping = candidate.cwiseMax(shaping.b_min);  // eq. 16
    const Vector3<Scalar> mass_target =
        nominal.mass.cwiseProduct(g.damping).cwiseQuotient(nominal.damping);  // eq. 17

    const Scalar two_gamma_dt = Scalar(2) * parameters_.gamma * dt;
    const Scalar stiffness_step =
        two_gamma_dt * detail::smallest_active_stiffness(g.stiffness, nominal.stiffness);
    const Scalar mass_step = two_gamma_dt * shaping.b_min;
    g.stiffness = stiffness_target.cwiseMin((g.stiffness.array() + stiffness_step).matrix());  // eq. 22
    g.mass = mass_target.cwiseMin((g.mass.array() + mass_step).matrix());                      // eq. 22
  }

  Parameters parameters_;
  AdmittanceGains<Scalar> gains_;
  Eigen::Matrix<Scalar, 2, 1> compliance_;  // filtered 1 - alpha, [translational, rotational]
  Scalar blend_dt_ = Scalar(0);             // the dt that blend_ is for (0: none yet)
  Scalar blend_ = Scalar(1);
};

template <typename Scalar_>
struct TankParameters {
  using Scalar = Scalar_;
  Scalar initial_energy = Scalar(0.25);  // J
  Scalar min_energy = Scalar(0.01);      // T_min, J: the tank never pays below it
  Scalar max_energy = Scalar(0.5);       // T_max, J: the cap; also the level of full adaptation
};

template <typename Scalar_>
struct EnergyTankParameters {
  using Scalar = Scalar_;
  VariableParameters<Scalar> variable;
  TankParameters<Scalar> tank;
};

template <typename S>
EnergyTankParameters<S> paper_tank_parameters() noexcept {
  return EnergyTankParameters<S>{};
}

// Passivity by an energy tank (Ferraguti, Secchi, Fantuzzi et al., ICRA 2013, IJRR 2019). Tank state
// x_t, energy T = x_t^2 / 2 in [T_min, T_max]; power balance T' = sigma e'^T B e' - w, where
// w = 1/2 e'^T M' e' + 1/2 e^T K' e is the power of the gain variation (eq. 18) and sigma = 1 below
// the cap. Storage plus tank, V + T, then grows only by the port power e'^T f: passive.
//
// Adaptation rule (the paper's "adaptation governed by the stored tank energy", Sec. 4.3): the gains
// take the fraction rho = (T - T_min) / (T_max - T_min) of the variable law's variation away from the
// nominal gains, G = G0 + rho (G_var - G0). A pure veto of energy-injecting variations would leave the
// law identical to the variable one while contact builds up (falling gains have w < 0), so the tank
// would make no difference to the peak force; scaling the adaptation authority by the tank level is
// the modulation in which a tank gates how far a variable impedance may depart from a passive
// nominal one. With an ample tank (rho = 1) the law is the variable law. A variation with w > 0 is
// applied only as far as the tank can pay without going below T_min (V is linear in the gains at a
// fixed state, so a fraction lambda of the variation costs lambda w); the rest waits, the gains hold.
// Variations with w < 0 return their energy to the tank.
template <typename Scalar_>
class EnergyTankGains {
 public:
  using Scalar = Scalar_;
  using Parameters = EnergyTankParameters<Scalar>;

  explicit EnergyTankGains(const Parameters& parameters = paper_tank_parameters<Scalar>()) noexcept
      : parameters_(parameters), variable_(parameters.variable) {
    reset();
  }

  Validation validate() const noexcept {
    const Validation v = variable_.validate();
    if (!v) return v;
    const TankParameters<Scalar>& t = parameters_.tank;
    if (!(t.min_energy >= Scalar(0)) || !std::isfinite(t.min_energy))
      return Validation::failure("tank.min_energy", double(t.min_energy), "must be >= 0");
    if (!(t.max_energy > t.min_energy) || !std::isfinite(t.max_energy))
      return Validation::failure("tank.max_energy", double(t.max_energy), "must be finite and > min_energy");
    if (!(t.initial_energy >= t.min_energy && t.initial_energy <= t.max_energy))
      return Validation::failure("tank.initial_energy", double(t.initial_energy),
                                 "must lie in [min_energy, max_energy]");
    return Validation{};
  }

  void reset() noexcept {
    variable_.reset();
    gains_ = parameters_.variable.nominal;
    energy_ = parameters_.tank.initial_energy;
  }

  const AdmittanceGains<Scalar>& gains() const noexcept { return gains_; }
  // The gains the variable law asks for before the tank's modulation.
  const AdmittanceGains<Scalar>& desired_gains() const noexcept { return variable_.gains(); }
  Eigen::Matrix<Scalar, 2, 1> alpha() const noexcept { return variable_.alpha(); }
  Scalar tank_energy() const noexcept { return energy_; }
  // x_t with T = x_t^2 / 2.
  Scalar tank_state() const noexcept { return std::sqrt(Scalar(2) * energy_); }
  Scalar gamma() const noexcept { return variable_.gamma(); }
  Scalar minimum_damping(int part) const noexcept { return variable_.minimum_damping(part); }

  void adapt(const Wrench<Scalar>& drive, const AdmittanceError<Scalar>& error, Scalar dt) noexcept {
    variable_.adapt(drive, error, dt);
    const TankParameters<Scalar>& tank = parameters_.tank;
    const Scalar level = (energy_ - tank.min_energy) / (tank.max_energy - tank.min_energy);
    const Scalar rho = std::min(Scalar(1), std::max(Scalar(0), level));
    AdmittanceGains<Scalar> candidate = parameters_.variable.nominal;
    blend(candidate, variable_.gains(), rho);

    const Scalar injected = storage(candidate, error) - storage(gains_, error);
    if (injected > Scalar(0)) {
      const Scalar affordable = std::min(Scalar(1), (energy_ - tank.min_energy) / injected);
      blend(gains_, candidate, affordable);
      energy_ = std::max(tank.min_energy, energy_ - affordable * injected);
    } else {
      gains_ = candidate;
      energy_ = std::min(tank.max_energy, energy_ - injected);
    }
  }

  // sigma of the power balance: dissipated energy is stored while the tank is below its cap.
  void absorb_dissipation(Scalar energy) noexcept {
    energy_ = std::min(parameters_.tank.max_energy, energy_ + energy);
  }

 private:
  static void blend(ImpedanceGains<Scalar>& from, const ImpedanceGains<Scalar>& to,
                    Scalar fraction) noexcept {
    from.mass += fraction * (to.mass - from.mass);
    from.damping += fraction * (to.damping - from.damping);
    from.stiffness += fraction * (to.stiffness - from.stiffness);
  }
  static void blend(AdmittanceGains<Scalar>& from, const AdmittanceGains<Scalar>& to,
                    Scalar fraction) noexcept {
    blend(from.translational, to.translational, fraction);
    blend(from.rotational, to.rotational, fraction);
  }

  Parameters parameters_;
  VariableGains<Scalar> variable_;
  AdmittanceGains<Scalar> gains_;
  Scalar energy_ = Scalar(0);
};

}  // namespace vamm
