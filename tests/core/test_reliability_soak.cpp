// Soak: 10^6 cycles at 1 kHz per gain law with random bounded wrenches (|f| <= 100 N, |tau| <= 5 N m,
// each held for a random 1..2000 cycles so that slow as well as fast content drives the admittance)
// and random references. Checked at every cycle: no NaN, tank energy never below its floor; at the
// end: the passivity balance of the fixed and tank laws, with the port energy summed here from the
// observed offsets; for the fixed law, the offset stays within the analytic bound of a linear
// oscillator driven by a bounded force.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "vamm/admittance.hpp"

namespace {

constexpr long kCycles = 1000000;
constexpr double kDt = 0.001;
constexpr double kMaxForce = 100.0;
constexpr double kMaxTorque = 5.0;

class RandomDrive {
 public:
  explicit RandomDrive(unsigned seed) : rng_(seed) {}

  // A wrench with |f| <= 100 N and |tau| <= 5 N m, and a reference pose and twist, changed at random times.
  void advance() {
    if (--hold_ > 0) return;
    hold_ = std::uniform_int_distribution<int>(1, 2000)(rng_);
    wrench.head<3>() = kMaxForce * unit(rng_) * direction();
    wrench.tail<3>() = kMaxTorque * unit(rng_) * direction();
    reference.position = Eigen::Vector3d(symmetric(rng_), symmetric(rng_), symmetric(rng_));
    reference.orientation =
        Eigen::Quaterniond(normal(rng_), normal(rng_), normal(rng_), normal(rng_)).normalized();
    for (int i = 0; i < 6; ++i) twist(i) = symmetric(rng_);
  }

  vamm::Wrenchd wrench = vamm::Wrenchd::Zero();
  vamm::Posed reference;
  vamm::Twistd twist = vamm::Twistd::Zero();

 private:
  Eigen::Vector3d direction() {
    const Eigen::Vector3d d(normal(rng_), normal(rng_), normal(rng_));
    return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
  }

  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> unit{0.0, 1.0};
  std::uniform_real_distribution<double> symmetric{-1.0, 1.0};
  std::normal_distribution<double> normal{0.0, 1.0};
  int hold_ = 0;
};

template <typename Law>
double tank_energy(const vamm::Admittance<Law>&) {
  return 0.0;
}
double tank_energy(const vamm::EnergyTankAdmittance<double>& admittance) {
  return admittance.gain_law().tank_energy();
}
template <typename Law>
double tank_floor(const vamm::Admittance<Law>&) {
  return 0.0;
}
double tank_floor(const vamm::EnergyTankAdmittance<double>&) {
  return vamm::TankParameters<double>{}.min_energy;
}

// V of eq. 19 from the state, written out here: 1/2 v^T M v + 1/2 e^T K e for the translation and
// the rotation's kinetic part, and 2 eps^T K_O eps for the rotational spring of eq. 11 (its potential).
double storage_of(const vamm::AdmittanceGains<double>& g, const vamm::AdmittanceError<double>& e) {
  const Eigen::Vector3d v = e.twist.head<3>(), w = e.twist.tail<3>(), eps = e.orientation.vec();
  return 0.5 * (v.array().square() * g.translational.mass.array()).sum() +
         0.5 * (e.position.array().square() * g.translational.stiffness.array()).sum() +
         0.5 * (w.array().square() * g.rotational.mass.array()).sum() +
         2.0 * (eps.array().square() * g.rotational.stiffness.array()).sum();
}

// The L1 norm of the impulse response of m x'' + b x' + k x = f for 0 < zeta < 1:
// (1/k) coth(pi zeta / (2 sqrt(1 - zeta^2))), so |x| <= that times max |f| from rest, for any f.
double oscillator_gain(double m, double b, double k) {
  const double zeta = b / (2.0 * std::sqrt(m * k));
  REQUIRE(zeta < 1.0);
  return 1.0 / (k * std::tanh(double(EIGEN_PI) * zeta / (2.0 * std::sqrt(1.0 - zeta * zeta))));
}

struct SoakResult {
  long non_finite = 0;
  long below_floor = 0;
  double port_energy = 0.0;  // sum of f . (e_{k+1} - e_k) + tau . theta_k, from the observed offsets
  double port_magnitude = 0.0;
  double dissipated = 0.0;  // sum of dt vbar^T B vbar with vbar the observed mean offset rate of a step
  Eigen::Vector3d max_offset = Eigen::Vector3d::Zero();
  double start_energy = 0.0;  // V + T at the start
  double end_energy = 0.0;
  double smallest_tank = std::numeric_limits<double>::infinity();
};

// The paper's gains (Table 2, Sec. 4.3) for every law.
vamm::AdmittanceGains<double> paper_parameters(vamm::FixedGains<double>*) {
  return vamm::paper_nominal_gains<double>();
}
vamm::VariableParameters<double> paper_parameters(vamm::VariableGains<double>*) {
  return vamm::paper_variable_parameters<double>();
}
vamm::EnergyTankParameters<double> paper_parameters(vamm::EnergyTankGains<double>*) {
  return vamm::paper_tank_parameters<double>();
}

template <typename Law>
SoakResult soak(unsigned seed) {
  vamm::Admittance<Law> admittance{paper_parameters(static_cast<Law*>(nullptr))};
  RandomDrive drive(seed);
  SoakResult result;
  result.start_energy = storage_of(admittance.gains(), admittance.error()) + tank_energy(admittance);
  for (long k = 0; k < kCycles; ++k) {
    drive.advance();
    const vamm::AdmittanceError<double> before = admittance.error();
    const vamm::Status status = admittance.step(drive.reference, drive.twist, drive.wrench, kDt);
    const vamm::AdmittanceError<double>& after = admittance.error();
    const bool finite = vamm::ok(status) && admittance.compliant_twist().allFinite() &&
                        admittance.compliant_pose().position.allFinite() && after.twist.allFinite();
    if (!finite) ++result.non_finite;
    const double tank = tank_energy(admittance);
    result.smallest_tank = std::min(result.smallest_tank, tank);
    if (tank < tank_floor(admittance)) ++result.below_floor;
    // Rotation of the offset over the step, in world axes: dQ_{k+1} = exp(theta) (x) dQ_k.
    const Eigen::AngleAxisd turn(after.orientation * before.orientation.conjugate());
    const Eigen::Vector3d theta = turn.angle() * turn.axis();
    const double power =
        drive.wrench.head<3>().dot(after.position - before.position) + drive.wrench.tail<3>().dot(theta);
    result.port_energy += power;
    result.port_magnitude += std::abs(power);
    const Eigen::Vector3d mean_velocity = (after.position - before.position) / kDt, mean_rate = theta / kDt;
    result.dissipated +=
        kDt * ((mean_velocity.array().square() * admittance.gains().translational.damping.array()).sum() +
               (mean_rate.array().square() * admittance.gains().rotational.damping.array()).sum());
    result.max_offset = result.max_offset.cwiseMax(after.position.cwiseAbs());
  }
  result.end_energy = storage_of(admittance.gains(), admittance.error()) + tank_energy(admittance);
  return result;
}

}  // namespace

TEST_CASE("soak, fixed gains: finite, within the oscillator bound, and passive") {
  const SoakResult r = soak<vamm::FixedGains<double>>(1);
  REQUIRE(r.non_finite == 0);
  const vamm::ImpedanceGains<double> g = vamm::paper_nominal_gains<double>().translational;
  for (int i = 0; i < 3; ++i) {
    const double bound = kMaxForce * oscillator_gain(g.mass(i), g.damping(i), g.stiffness(i));
    INFO("axis " << i << ": max offset " << r.max_offset(i) << " m, bound " << bound << " m");
    REQUIRE(r.max_offset(i) <= bound);
    REQUIRE(r.max_offset(i) > 0.2 * bound);  // the drive did reach the bound's scale
  }
  // The trapezoidal rule balances the linear part exactly; what is left is the midpoint rule of the
  // rotational spring and rounding (2e-10 of the energy that passed the port in this run).
  // With fixed gains the balance is an equality: V_end = V_0 + port - dissipated.
  const double residual = r.end_energy - (r.start_energy + r.port_energy - r.dissipated);
  INFO("V_end - (V_0 + port - dissipated) = " << residual << " J; port " << r.port_magnitude << " J");
  REQUIRE(r.dissipated > 0.0);
  REQUIRE(std::abs(residual) <= 1e-8 * r.port_magnitude);
  REQUIRE(r.end_energy <= r.start_energy + r.port_energy + 1e-5 * r.port_magnitude);
}

TEST_CASE("soak, variable gains: finite for a million random cycles") {
  const SoakResult r = soak<vamm::VariableGains<double>>(2);
  REQUIRE(r.non_finite == 0);
  REQUIRE(r.max_offset.allFinite());
}

TEST_CASE("soak, energy tank: finite, the tank never below its floor, storage plus tank passive") {
  const SoakResult r = soak<vamm::EnergyTankGains<double>>(3);
  REQUIRE(r.non_finite == 0);
  REQUIRE(r.below_floor == 0);
  INFO("smallest tank energy " << r.smallest_tank << " J");
  REQUIRE(r.smallest_tank >= vamm::TankParameters<double>{}.min_energy);
  INFO("V + T at the end - start - port = " << r.end_energy - r.start_energy - r.port_energy << " J of "
                                            << r.port_magnitude);
  REQUIRE(r.end_energy <= r.start_energy + r.port_energy + 1e-5 * r.port_magnitude);
}
