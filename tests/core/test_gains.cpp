#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "vamm/admittance.hpp"

namespace {

using vamm::Posed;
using vamm::Twistd;
using vamm::Wrenchd;
using Vec3 = Eigen::Vector3d;

// A variable law without the alpha filter, so that eq. 13-17 can be checked sample by sample.
vamm::VariableParameters<double> unfiltered() {
  auto p = vamm::paper_variable_parameters<double>();
  p.alpha_time_constant = 0.0;
  return p;
}

Wrenchd force(double fx, double fy = 0, double fz = 0) {
  Wrenchd w = Wrenchd::Zero();
  w.head<3>() = Vec3(fx, fy, fz);
  return w;
}

// V of eq. 19 written out independently of the library: 1/2 e'^T M e' + 1/2 e^T K e per part, with
// the rotational potential 2 d_eps^T K_O d_eps whose gradient is the spring of eq. 11.
double storage_from_outside(const vamm::AdmittanceGains<double>& g, const vamm::AdmittanceError<double>& e) {
  double v = 0.0;
  for (int i = 0; i < 3; ++i) {
    v += 0.5 * g.translational.mass(i) * e.twist(i) * e.twist(i);
    v += 0.5 * g.translational.stiffness(i) * e.position(i) * e.position(i);
    v += 0.5 * g.rotational.mass(i) * e.twist(3 + i) * e.twist(3 + i);
    v += 2.0 * g.rotational.stiffness(i) * e.orientation.vec()(i) * e.orientation.vec()(i);
  }
  return v;
}

double tank_energy(const vamm::FixedAdmittance<double>&) { return 0.0; }
double tank_energy(const vamm::VariableAdmittance<double>&) { return 0.0; }
double tank_energy(const vamm::EnergyTankAdmittance<double>& a) { return a.gain_law().tank_energy(); }

// Runs 10^5 steps with random bounded wrenches and returns the largest excess of V + T over its
// initial value plus the port energy (the sum of dt mean(e')^T f), all measured from outside.
template <typename Admittance>
double passivity_excess(Admittance& adm, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dt = 1e-3;
  const double start = storage_from_outside(adm.gains(), adm.error()) + tank_energy(adm);
  double port = 0.0, excess = -1e300;
  Wrenchd held = Wrenchd::Zero();
  for (int k = 0; k < 100000; ++k) {
    if (k % 250 == 0)  // a new bounded wrench every 0.25 s, plus noise at every step
      for (int i = 0; i < 6; ++i) held(i) = (i < 3 ? 25.0 : 1.5) * unit(rng);
    Wrenchd w = held;
    for (int i = 0; i < 6; ++i) w(i) += (i < 3 ? 3.0 : 0.2) * unit(rng);
    const vamm::Twistd before = adm.error().twist;
    REQUIRE(adm.step(Posed{}, Twistd::Zero(), w, dt) == vamm::Status::Ok);
    port += dt * (0.5 * (before + adm.error().twist)).dot(w);
    const double now = storage_from_outside(adm.gains(), adm.error()) + tank_energy(adm);
    excess = std::max(excess, now - start - port);
  }
  return excess;
}

double trajectory_gap(vamm::VariableAdmittance<double>& a, vamm::EnergyTankAdmittance<double>& b,
                      std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double gap = 0.0;
  Wrenchd w = Wrenchd::Zero();
  for (int k = 0; k < 20000; ++k) {
    if (k % 500 == 0)
      for (int i = 0; i < 6; ++i) w(i) = (i < 3 ? 25.0 : 1.5) * unit(rng);
    a.step(Posed{}, Twistd::Zero(), w, 1e-3);
    b.step(Posed{}, Twistd::Zero(), w, 1e-3);
    gap = std::max(gap, (a.compliant_pose().position - b.compliant_pose().position).norm());
    gap = std::max(gap,
                   (a.gains().translational.stiffness - b.gains().translational.stiffness).norm() / 1600.0);
    gap = std::max(gap, (a.gains().rotational.mass - b.gains().rotational.mass).norm() / 3.0);
  }
  return gap;
}

}  // namespace

TEST_CASE("eq. 13: alpha is 0 at zero force and rises toward, never reaching, 1") {
  vamm::VariableGains<double> law(unfiltered());
  const vamm::AdmittanceError<double> rest;
  law.adapt(Wrenchd::Zero(), rest, 1e-3);
  CHECK(law.alpha()(0) == 0.0);
  CHECK(law.alpha()(1) == 0.0);
  double previous = 0.0;
  for (const double f : {0.5, 2.0, 8.9442719, 20.0, 100.0, 1e3, 1e6}) {
    law.reset();
    Wrenchd w = Wrenchd::Zero();
    w(1) = f;      // force along y
    w(3) = f / 3;  // torque about x
    law.adapt(w, rest, 1e-3);
    const double alpha = law.alpha()(0);
    CHECK(alpha > previous);
    CHECK(alpha < 1.0);
    CHECK(alpha == Approx(f * f / (80.0 + f * f)).epsilon(1e-12));
    CHECK(law.alpha()(1) == Approx((f * f / 9) / (1.0 + f * f / 9)).epsilon(1e-12));
    previous = alpha;
  }
  // xi = 80 N^2 gives alpha = 1/2 at |f| = sqrt(80) = 8.94 N.
  law.reset();
  law.adapt(force(std::sqrt(80.0)), rest, 1e-3);
  CHECK(law.alpha()(0) == Approx(0.5));
  CHECK(law.gains().translational.stiffness(0) < 1600.0);
  CHECK(law.gains().translational.stiffness(0) > 0.0);
}

TEST_CASE("eq. 14-17: K = (1 - alpha) K0, B from eq. 15 saturated at b_min, M = M0 B / B0") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const auto p = unfiltered();
  const auto& n = p.nominal;
  for (int trial = 0; trial < 200; ++trial) {
    vamm::VariableGains<double> law(p);
    vamm::AdmittanceError<double> state;
    Wrenchd w;
    for (int i = 0; i < 6; ++i) {
      w(i) = (i < 3 ? 20.0 : 0.5) * unit(rng);
      state.twist(i) = 0.3 * unit(rng);
    }
    law.adapt(w, state, 1e-3);
    const double alpha_t = w.head<3>().squaredNorm() / (80.0 + w.head<3>().squaredNorm());
    const double alpha_r = w.tail<3>().squaredNorm() / (1.0 + w.tail<3>().squaredNorm());
    const auto& t = law.gains().translational;
    const auto& r = law.gains().rotational;
    for (int i = 0; i < 3; ++i) {
      CHECK(t.stiffness(i) == Approx((1 - alpha_t) * n.translational.stiffness(i)).epsilon(1e-12));
      CHECK(r.stiffness(i) == Approx((1 - alpha_r) * n.rotational.stiffness(i)).epsilon(1e-12));
      const double bt =
          std::max(100.0, n.translational.damping(i) -
                              (alpha_t * 100.0 * std::abs(state.twist(i)) + 50.0 * std::abs(w(i))));
      const double br =
          std::max(1.0, n.rotational.damping(i) -
                            (alpha_r * 50.0 * std::abs(state.twist(3 + i)) + 30.0 * std::abs(w(3 + i))));
      CHECK(t.damping(i) == Approx(bt).epsilon(1e-12));
      CHECK(r.damping(i) == Approx(br).epsilon(1e-12));
      CHECK(t.mass(i) == Approx(n.translational.mass(i) * bt / n.translational.damping(i)).epsilon(1e-12));
      CHECK(r.mass(i) == Approx(n.rotational.mass(i) * br / n.rotational.damping(i)).epsilon(1e-12));
    }
  }
}

TEST_CASE(
    "eq. 15-17 with the Sec. 4.3 values: the translational damping reaches b_min at 14 N, M falls to 50") {
  vamm::VariableGains<double> law(unfiltered());
  law.adapt(force(14.0), vamm::AdmittanceError<double>{}, 1e-3);
  CHECK(law.gains().translational.damping(0) == Approx(100.0));
  CHECK(law.gains().translational.mass(0) == Approx(50.0));
  CHECK(law.gains().translational.damping(1) == Approx(800.0));
}

TEST_CASE("the damping never falls below b_min, whatever the force and the velocity") {
  vamm::VariableGains<double> law(unfiltered());
  vamm::AdmittanceError<double> fast;
  fast.twist.setConstant(50.0);
  Wrenchd huge;
  huge << 1e5, -1e6, 3e4, 1e3, -2e4, 5e2;
  law.adapt(huge, fast, 1e-3);
  CHECK(law.gains().translational.damping.minCoeff() == 100.0);
  CHECK(law.gains().rotational.damping.minCoeff() == 1.0);
  CHECK(law.gains().translational.stiffness.minCoeff() > 0.0);
}

TEST_CASE("after a force step is removed K and M climb back no faster than eq. 22, and fall at once") {
  for (const double tau : {0.0, 0.02}) {
    CAPTURE(tau);
    auto p = vamm::paper_variable_parameters<double>();
    p.alpha_time_constant = tau;
    vamm::VariableAdmittance<double> adm(p);
    const double dt = 1e-3, gamma = p.gamma;
    const auto& n = p.nominal.translational;
    bool fell_without_delay = true, climbed_within_bound = true;
    double recovered_at = -1.0;
    for (int k = 0; k < 12000; ++k) {
      const bool pushing = k >= 500 && k < 2500;
      const auto before = adm.gains().translational;
      REQUIRE(adm.step(Posed{}, Twistd::Zero(), pushing ? force(30.0, 0, 0) : Wrenchd::Zero(), dt) ==
              vamm::Status::Ok);
      const auto& now = adm.gains().translational;
      const double compliance = 1.0 - adm.gain_law().alpha()(0);
      for (int i = 0; i < 3; ++i) {
        if (now.stiffness(i) < before.stiffness(i))  // falling: exactly eq. 14 of the filtered alpha
          fell_without_delay =
              fell_without_delay && std::abs(now.stiffness(i) - compliance * n.stiffness(i)) < 1e-9;
        const double k_bound = 2 * gamma * before.stiffness.minCoeff() * dt * (1 + 1e-12);
        const double m_bound = 2 * gamma * 100.0 * dt * (1 + 1e-12);
        climbed_within_bound = climbed_within_bound && now.stiffness(i) - before.stiffness(i) <= k_bound &&
                               now.mass(i) - before.mass(i) <= m_bound;
      }
      CHECK(adm.monitor().last().rate_condition_met);
      if (k == 2499) {
        // Under 30 N the stiffness fell to (1 - alpha) K0 within the push: no rate limit on the way down.
        CHECK(now.stiffness(0) == Approx(1600.0 * 80.0 / (80.0 + 900.0)).epsilon(1e-6));
        CHECK(now.mass(0) == Approx(50.0));
      }
      if (k > 2500 && recovered_at < 0 && now.stiffness(0) >= n.stiffness(0) * (1 - 1e-12) &&
          now.mass(0) >= n.mass(0) * (1 - 1e-12))
        recovered_at = k * dt;
    }
    CHECK(fell_without_delay);
    CHECK(climbed_within_bound);
    // The climb is rate-limited: M needs at least (400 - 50) / (2 gamma b_min) = 3.5 s, K at least
    // ln(1600 / 130.6) / (2 gamma) = 2.5 s at the fastest eq. 22 allows.
    CHECK(recovered_at - 2.5 >= 3.5 - 2 * dt);
    CHECK(recovered_at > 0);
  }
}

TEST_CASE("passivity from outside: V + T never exceeds its start plus the port energy (fixed and tank)") {
  vamm::FixedAdmittance<double> fixed(vamm::paper_nominal_gains<double>());
  const double fixed_excess = passivity_excess(fixed, 31);
  vamm::EnergyTankAdmittance<double> tank(vamm::paper_tank_parameters<double>());
  const double tank_excess = passivity_excess(tank, 31);
  vamm::VariableAdmittance<double> variable(vamm::paper_variable_parameters<double>());
  const double variable_excess = passivity_excess(variable, 31);
  WARN("largest excess of V + T over start + port energy in 1e5 steps [J]: fixed "
       << fixed_excess << ", energy tank " << tank_excess << ", variable " << variable_excess);
  // Translation balances energy exactly under the trapezoidal rule; the residual is the midpoint
  // evaluation of the nonlinear rotational spring and round-off.
  CHECK(fixed_excess < 1e-6);
  CHECK(tank_excess < 1e-6);
  CHECK(tank.gain_law().tank_energy() >= vamm::paper_tank_parameters<double>().tank.min_energy);
  CHECK(tank.gain_law().tank_energy() <= vamm::paper_tank_parameters<double>().tank.max_energy);
  // The variable law is not passive by construction: its excess is what the tank exists to remove.
  CHECK(std::isfinite(variable_excess));
}

TEST_CASE("with an ample tank the tank law equals the variable law") {
  auto p = vamm::paper_tank_parameters<double>();
  p.tank.max_energy = 1e9;
  p.tank.initial_energy = 1e9;
  vamm::VariableAdmittance<double> variable(p.variable);
  vamm::EnergyTankAdmittance<double> tank(p);
  CHECK(trajectory_gap(variable, tank, 41) < 1e-6);
}

TEST_CASE("a tank at its floor adapts nothing until damping has refilled it") {
  auto p = vamm::paper_tank_parameters<double>();
  p.tank.initial_energy = p.tank.min_energy;
  vamm::EnergyTankAdmittance<double> tank(p);
  vamm::VariableAdmittance<double> variable(p.variable);
  tank.step(Posed{}, Twistd::Zero(), force(20.0, -5.0, 3.0), 1e-3);
  variable.step(Posed{}, Twistd::Zero(), force(20.0, -5.0, 3.0), 1e-3);
  // rho = 0 on the first step: the nominal gains, while the variable law has already moved.
  CHECK(tank.gains().translational.stiffness == p.variable.nominal.translational.stiffness);
  CHECK(tank.gains().rotational.mass == p.variable.nominal.rotational.mass);
  CHECK(variable.gains().translational.stiffness(0) < 1600.0);
  CHECK(tank.gain_law().desired_gains().translational.stiffness == variable.gains().translational.stiffness);
  for (int k = 0; k < 3000; ++k) tank.step(Posed{}, Twistd::Zero(), force(20.0, -5.0, 3.0), 1e-3);
  CHECK(tank.gain_law().tank_energy() > p.tank.min_energy);
  CHECK(tank.gains().translational.stiffness(0) < 1600.0);
}

TEST_CASE("the alpha filter follows its exact first-order response when dt changes between steps") {
  // Under a constant force the filtered 1 - alpha relaxes as c(t) = c_ss + (1 - c_ss) exp(-t / tau),
  // whatever the steps; a blend factor kept from an earlier dt would miss it.
  auto p = vamm::paper_variable_parameters<double>();
  const double tau = 0.02;
  p.alpha_time_constant = tau;
  vamm::VariableGains<double> law(p);
  const Wrenchd drive = force(12.0, -5.0, 3.0);
  const double f2 = drive.head<3>().squaredNorm();
  const double steady = p.translational.xi / (p.translational.xi + f2);
  double t = 0.0;
  for (const double dt : {1e-3, 1e-3, 4e-3, 4e-3, 2.5e-4, 1e-3, 1e-2, 1e-3}) {
    law.adapt(drive, vamm::AdmittanceError<double>{}, dt);
    t += dt;
    const double expected = steady + (1.0 - steady) * std::exp(-t / tau);
    CHECK(1.0 - law.alpha()(0) == Approx(expected).epsilon(1e-12));
  }
}
