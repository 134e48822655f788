// The admittance step (eq. 10, 11) over the three gain laws, on arbitrary references, wrenches and time
// steps: a rejected input leaves zero twist and the state as it was; an accepted one gives a finite,
// unit-quaternion compliant pose, and the tank stays within its bounds.
#include <cstring>

#include "fuzz_input.hpp"
#include "vamm/admittance.hpp"

namespace {

using vamm::fuzz::expect;

void perturb(vamm::fuzz::Input& input, vamm::ImpedanceGains<double>& gains) {
  if (input.flag()) gains.mass(input.choice(3)) = input.number(1000.0);
  if (input.flag()) gains.damping(input.choice(3)) = input.number(1000.0);
  if (input.flag()) gains.stiffness(input.choice(3)) = input.number(5000.0);
}

vamm::FixedGains<double>::Parameters parameters(vamm::fuzz::Input& input, vamm::FixedGains<double>*) {
  vamm::AdmittanceGains<double> gains = vamm::paper_nominal_gains<double>();
  if (input.flag()) perturb(input, input.flag() ? gains.translational : gains.rotational);
  return gains;
}

vamm::VariableGains<double>::Parameters parameters(vamm::fuzz::Input& input, vamm::VariableGains<double>*) {
  vamm::VariableParameters<double> p = vamm::paper_variable_parameters<double>();
  if (input.flag()) perturb(input, input.flag() ? p.nominal.translational : p.nominal.rotational);
  if (input.flag()) p.translational.b_min = input.number(200.0);
  if (input.flag()) p.gamma = input.number(1.5);
  if (input.flag()) p.alpha_time_constant = input.number(0.1);
  return p;
}

vamm::EnergyTankGains<double>::Parameters parameters(vamm::fuzz::Input& input,
                                                     vamm::EnergyTankGains<double>*) {
  vamm::EnergyTankParameters<double> p = vamm::paper_tank_parameters<double>();
  p.variable = parameters(input, static_cast<vamm::VariableGains<double>*>(nullptr));
  if (input.flag()) p.tank.min_energy = input.number(0.1);
  if (input.flag()) p.tank.max_energy = input.number(1.0);
  if (input.flag()) p.tank.initial_energy = input.number(1.0);
  return p;
}

template <typename Law>
double tank_energy(const vamm::Admittance<Law>&) {
  return 0.0;
}
double tank_energy(const vamm::EnergyTankAdmittance<double>& admittance) {
  return admittance.gain_law().tank_energy();
}

template <typename Law>
void check_tank(const vamm::Admittance<Law>&, const typename Law::Parameters&) {}
void check_tank(const vamm::EnergyTankAdmittance<double>& admittance,
                const vamm::EnergyTankParameters<double>& parameters) {
  const double energy = admittance.gain_law().tank_energy();
  expect(energy >= parameters.tank.min_energy && energy <= parameters.tank.max_energy,
         "tank energy outside [min_energy, max_energy]");
}

template <typename T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <typename Law>
void run(vamm::fuzz::Input& input) {
  const typename Law::Parameters p = parameters(input, static_cast<Law*>(nullptr));
  if (!Law(p).validate().valid()) {
    bool threw = false;
    try {
      vamm::Admittance<Law> rejected(p);
    } catch (const vamm::Error&) {
      threw = true;
    }
    expect(threw, "an invalid configuration must throw vamm::Error");
    return;
  }
  vamm::Admittance<Law> admittance(p);
  while (!input.empty()) {
    vamm::Pose<double> reference;
    vamm::Vector4<double> wxyz;
    input.fill(reference.position, 2.0);
    input.fill(wxyz, 1.0);
    reference.orientation = vamm::from_wxyz(wxyz);
    vamm::Twist<double> reference_twist;
    vamm::Wrench<double> wrench;
    input.fill(reference_twist, 1.0);
    input.fill(wrench, 100.0);
    const double dt = input.flag() ? input.number(0.01) : 0.001;

    const vamm::AdmittanceError<double> error_before = admittance.error();
    const vamm::AdmittanceGains<double> gains_before = admittance.gains();
    const double tank_before = tank_energy(admittance);
    const vamm::Status status = admittance.step(reference, reference_twist, wrench, dt);
    const bool finite = reference.position.allFinite() && wxyz.allFinite() && reference_twist.allFinite() &&
                        wrench.allFinite();
    if (!finite || !(dt > 0.0) || !std::isfinite(dt)) expect(!vamm::ok(status), "bad input accepted");
    if (vamm::ok(status)) {
      expect(admittance.compliant_twist().allFinite(), "non-finite compliant twist");
      expect(admittance.compliant_pose().position.allFinite(), "non-finite compliant position");
      expect(std::abs(admittance.compliant_pose().orientation.norm() - 1.0) < 1e-9, "non-unit orientation");
      expect(admittance.error().twist.allFinite() && admittance.error().position.allFinite(),
             "non-finite state");
      check_tank(admittance, p);
    } else {
      expect(admittance.compliant_twist().isZero(0.0), "an error must command zero twist");
      expect(same_bytes(error_before.position, admittance.error().position) &&
                 same_bytes(error_before.twist, admittance.error().twist) &&
                 same_bytes(error_before.orientation, admittance.error().orientation),
             "an error must leave the state untouched");
      expect(same_bytes(gains_before, admittance.gains()), "an error must leave the gains untouched");
      expect(tank_before == tank_energy(admittance), "an error must leave the tank untouched");
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  vamm::fuzz::Input input(data, size);
  switch (input.choice(3)) {
    case 0:
      run<vamm::FixedGains<double>>(input);
      break;
    case 1:
      run<vamm::VariableGains<double>>(input);
      break;
    default:
      run<vamm::EnergyTankGains<double>>(input);
      break;
  }
  return 0;
}
