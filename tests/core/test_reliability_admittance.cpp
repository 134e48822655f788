// Bad input into the admittance step (eq. 10, 11) of every gain law: NaN or Inf in each component of
// the wrench, the reference pose and the reference twist, and dt <= 0, NaN or Inf. Each is refused
// with an error status and zero twist, the state is left as it was, and a run with bad inputs
// interleaved ends bit for bit where the clean run ends. Configuration errors name the field and value.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "vamm/admittance.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Inputs {
  vamm::Posed reference;
  vamm::Twistd twist = vamm::Twistd::Zero();
  vamm::Wrenchd wrench = vamm::Wrenchd::Zero();
  double dt = 0.001;
};

// A deterministic, nontrivial input sequence: a push that rotates in direction, a drifting reference.
Inputs good_inputs(int k) {
  const double t = 0.001 * k;
  Inputs in;
  in.reference.position << 0.5 + 0.1 * t, -0.02, 0.9;
  in.reference.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * t, Eigen::Vector3d(0, 0.6, 0.8)));
  in.twist << 0.1, 0, 0, 0, 0.18, 0.24;
  in.wrench << 20 * std::cos(3 * t), 15 * std::sin(2 * t), -5, 0.5 * std::sin(t), 0.2, -0.3 * std::cos(5 * t);
  return in;
}

// The k-th way of spoiling an input: one non-finite component somewhere, or a bad time step.
struct Spoiled {
  Inputs inputs;
  vamm::Status expected;
};

constexpr int kSpoilings = 3 + 4 + 6 + 6 + 2 * 3 + 5;

Spoiled spoil(Inputs in, int which) {
  const double bad = which % 2 == 0 ? kNaN : (which % 4 == 1 ? kInf : -kInf);
  int i = which;
  if (i < 3) {
    in.reference.position(i) = bad;
  } else if ((i -= 3) < 4) {
    in.reference.orientation.coeffs()(i) = bad;
  } else if ((i -= 4) < 6) {
    in.twist(i) = bad;
  } else if ((i -= 6) < 6) {
    in.wrench(i) = bad;
  } else if ((i -= 6) < 6) {
    // Finite but unusable orientations: zero, and one whose squared norm overflows.
    in.reference.orientation.coeffs().setZero();
    if (i >= 3) in.reference.orientation.coeffs()(i - 3) = 1e300;
  } else {
    const double steps[] = {0.0, -0.001, kNaN, kInf, -kInf};
    in.dt = steps[i - 6];
    return {in, vamm::Status::InvalidTimeStep};
  }
  return {in, vamm::Status::NonFiniteInput};
}

template <typename T>
bool same_bytes(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

template <typename Law>
double tank_energy(const vamm::Admittance<Law>&) {
  return 0.0;
}
double tank_energy(const vamm::EnergyTankAdmittance<double>& admittance) {
  return admittance.gain_law().tank_energy();
}

template <typename Law>
bool same_state(const vamm::Admittance<Law>& a, const vamm::Admittance<Law>& b) {
  return same_bytes(a.error().position, b.error().position) && same_bytes(a.error().twist, b.error().twist) &&
         same_bytes(a.error().orientation.coeffs(), b.error().orientation.coeffs()) &&
         same_bytes(a.gains(), b.gains()) && tank_energy(a) == tank_energy(b) &&
         same_bytes(a.compliant_pose().position, b.compliant_pose().position) &&
         same_bytes(a.compliant_pose().orientation.coeffs(), b.compliant_pose().orientation.coeffs());
}

}  // namespace

TEMPLATE_TEST_CASE("every non-finite input and bad time step is refused and leaves no trace", "",
                   vamm::FixedGains<double>, vamm::VariableGains<double>, vamm::EnergyTankGains<double>) {
  using Admittance = vamm::Admittance<TestType>;
  const typename TestType::Parameters parameters{};
  Admittance clean(parameters);
  Admittance injected(parameters);
  int refused = 0;
  for (int k = 0; k < 400; ++k) {
    const Inputs in = good_inputs(k);
    // Every cycle one spoiled input first; the injected twin must look as if it never came.
    const Spoiled bad = spoil(in, k % kSpoilings);
    const Admittance before = injected;
    const vamm::Status status =
        injected.step(bad.inputs.reference, bad.inputs.twist, bad.inputs.wrench, bad.inputs.dt);
    REQUIRE(status == bad.expected);
    REQUIRE(injected.compliant_twist().isZero(0.0));
    REQUIRE(same_state(injected, before));
    REQUIRE(injected.monitor().port_energy() == before.monitor().port_energy());
    ++refused;

    REQUIRE(clean.step(in.reference, in.twist, in.wrench, in.dt) == vamm::Status::Ok);
    REQUIRE(injected.step(in.reference, in.twist, in.wrench, in.dt) == vamm::Status::Ok);
    REQUIRE(same_state(injected, clean));
    REQUIRE(same_bytes(injected.compliant_twist(), clean.compliant_twist()));
  }
  REQUIRE(refused == 400);
  // The run did move: the check above compared a moving state, not two resting ones.
  REQUIRE(clean.error().position.norm() > 1e-4);
}

TEMPLATE_TEST_CASE("a finite input that overflows the state is refused and restored", "",
                   vamm::FixedGains<double>, vamm::VariableGains<double>, vamm::EnergyTankGains<double>) {
  vamm::Admittance<TestType> admittance{typename TestType::Parameters{}};
  const Inputs in = good_inputs(10);
  REQUIRE(admittance.step(in.reference, in.twist, in.wrench, in.dt) == vamm::Status::Ok);
  const vamm::Admittance<TestType> before = admittance;
  for (int axis = 0; axis < 6; ++axis) {
    Inputs huge = in;
    huge.wrench(axis) = 1e300;
    REQUIRE(admittance.step(huge.reference, huge.twist, huge.wrench, huge.dt) ==
            vamm::Status::NumericalFailure);
    REQUIRE(admittance.compliant_twist().isZero(0.0));
    REQUIRE(same_state(admittance, before));
  }
}

TEST_CASE("float admittance refuses NaN the same way") {
  vamm::Admittance<vamm::VariableGains<float>> admittance{vamm::VariableParameters<float>{}};
  vamm::Pose<float> reference;
  vamm::Wrench<float> wrench = vamm::Wrench<float>::Constant(1.0f);
  REQUIRE(admittance.step(reference, vamm::Twist<float>::Zero(), wrench, 0.001f) == vamm::Status::Ok);
  const vamm::AdmittanceError<float> before = admittance.error();
  wrench(4) = std::numeric_limits<float>::quiet_NaN();
  REQUIRE(admittance.step(reference, vamm::Twist<float>::Zero(), wrench, 0.001f) ==
          vamm::Status::NonFiniteInput);
  REQUIRE(admittance.compliant_twist().isZero(0.0f));
  REQUIRE(same_bytes(before.twist, admittance.error().twist));
}

#if defined(__cpp_exceptions)
namespace {

template <typename Law>
void require_rejected(const typename Law::Parameters& parameters, const std::string& field,
                      const std::string& value) {
  REQUIRE_FALSE(Law(parameters).validate().valid());
  REQUIRE_THROWS_WITH(vamm::Admittance<Law>(parameters), Catch::Matchers::Contains(field + " = " + value));
}

}  // namespace

TEST_CASE("every gain parameter is validated, naming the field and the value") {
  using Fixed = vamm::FixedGains<double>;
  using Variable = vamm::VariableGains<double>;
  using Tank = vamm::EnergyTankGains<double>;
  const vamm::AdmittanceGains<double> nominal = vamm::paper_nominal_gains<double>();
  for (int part = 0; part < 2; ++part) {
    const std::string prefix = part == 0 ? "translational." : "rotational.";
    for (int axis = 0; axis < 3; ++axis) {
      for (const double bad : {-1.0, kNaN, kInf}) {
        const std::string text = std::isnan(bad) ? "nan" : (bad < 0 ? "-1" : "inf");
        vamm::AdmittanceGains<double> g = nominal;
        (part == 0 ? g.translational : g.rotational).mass(axis) = bad;
        require_rejected<Fixed>(g, prefix + "mass", text);
        g = nominal;
        (part == 0 ? g.translational : g.rotational).damping(axis) = bad;
        require_rejected<Fixed>(g, prefix + "damping", text);
        g = nominal;
        (part == 0 ? g.translational : g.rotational).stiffness(axis) = bad;
        require_rejected<Fixed>(g, prefix + "stiffness", text);
      }
      vamm::AdmittanceGains<double> zero_mass = nominal;
      (part == 0 ? zero_mass.translational : zero_mass.rotational).mass(axis) = 0.0;
      require_rejected<Fixed>(zero_mass, prefix + "mass", "0");
    }
  }

  vamm::VariableParameters<double> v;
  v.translational.xi = 0.0;
  require_rejected<Variable>(v, "translational.xi", "0");
  v = {};
  v.rotational.beta1 = -2.0;
  require_rejected<Variable>(v, "rotational.beta1", "-2");
  v = {};
  v.translational.beta2 = kNaN;
  require_rejected<Variable>(v, "translational.beta2", "nan");
  v = {};
  v.translational.b_min = 900.0;  // above the nominal damping 800
  require_rejected<Variable>(v, "translational.damping", "800");
  v = {};
  v.rotational.b_min = -1.0;
  require_rejected<Variable>(v, "rotational.b_min", "-1");
  v = {};
  v.gamma = 1.0;
  require_rejected<Variable>(v, "gamma", "1");
  v = {};
  v.alpha_time_constant = -0.5;
  require_rejected<Variable>(v, "alpha_time_constant", "-0.5");

  vamm::EnergyTankParameters<double> t;
  t.tank.min_energy = -0.1;
  require_rejected<Tank>(t, "tank.min_energy", "-0.1");
  t = {};
  t.tank.max_energy = 0.005;  // below min_energy 0.01
  require_rejected<Tank>(t, "tank.max_energy", "0.005");
  t = {};
  t.tank.initial_energy = 2.0;
  require_rejected<Tank>(t, "tank.initial_energy", "2");
  t = {};
  t.variable.gamma = -0.1;
  require_rejected<Tank>(t, "gamma", "-0.1");
}
#endif
