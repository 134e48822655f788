// Built against the installed package with -fno-exceptions -fno-rtti, the way robot firmware includes
// the core. Checks that (1) a bad gain is refused without exceptions: validate() names it and step()
// answers InvalidConfiguration with a zero twist; (2) a good admittance yields along a push.
#include <cstdio>

#include <vamm/vamm.hpp>

namespace {

int refuses_bad_gain() {
  vamm::VariableParameters<double> bad = vamm::paper_variable_parameters<double>();
  bad.translational.b_min = -1.0;
  vamm::VariableAdmittance<double> admittance(bad);
  const vamm::Validation v = admittance.validate();
  const vamm::Status s = admittance.step(vamm::Pose<double>::identity(), vamm::Twist<double>::Zero(),
                                         vamm::Wrench<double>::Zero(), 1e-3);
  if (v.valid() || s != vamm::Status::InvalidConfiguration || !admittance.compliant_twist().isZero()) {
    std::printf("consumer: a negative b_min was not refused\n");
    return 1;
  }
  std::printf("consumer: refused without exceptions: %s = %g (%s); step -> %s\n", v.field, v.value, v.reason,
              vamm::to_string(s));
  return 0;
}

int yields_along_push() {
  vamm::VariableAdmittance<double> admittance(vamm::paper_variable_parameters<double>());
  vamm::Wrench<double> push = vamm::Wrench<double>::Zero();
  push(0) = 10.0;
  for (int i = 0; i < 1000; ++i)
    if (admittance.step(vamm::Pose<double>::identity(), vamm::Twist<double>::Zero(), push, 1e-3) !=
        vamm::Status::Ok)
      return 1;
  const double x = admittance.compliant_pose().position.x();
  std::printf("consumer: vamm %s, 1 s of a 10 N push along +x moved the compliant frame %.4f m\n",
              VAMM_VERSION_STRING, x);
  return x > 0.0 ? 0 : 1;
}

}  // namespace

int main() { return refuses_bad_gain() | yields_along_push(); }
