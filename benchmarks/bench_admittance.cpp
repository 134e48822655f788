// One step of the 6-DoF admittance (eq. 10, 11) over each gain law: fixed (Table 2), variable
// (eq. 13-17 with the eq. 22 rate bound) and energy tank. The wrench is the size of a door push
// (tens of newtons, a few newton metres), so the variable laws sit in their adapting range.
#include "bench_support.hpp"
#include "vamm/admittance.hpp"
#include "vamm/quaternion.hpp"

namespace {

// The paper's parameters of each law (Table 2, Sec. 4.3).
template <typename S>
vamm::AdmittanceGains<S> paper_parameters(const vamm::FixedGains<S>*) {
  return vamm::paper_nominal_gains<S>();
}
template <typename S>
vamm::VariableParameters<S> paper_parameters(const vamm::VariableGains<S>*) {
  return vamm::paper_variable_parameters<S>();
}
template <typename S>
vamm::EnergyTankParameters<S> paper_parameters(const vamm::EnergyTankGains<S>*) {
  return vamm::paper_tank_parameters<S>();
}

template <typename GainLaw_>
void BM_AdmittanceStep(benchmark::State& state) {
  using Scalar = typename GainLaw_::Scalar;
  vamm::Pose<Scalar> reference;
  reference.position << 0.538, -0.025, 0.895;
  reference.orientation =
      vamm::from_euler_xyz(Scalar(-EIGEN_PI / 2), Scalar(EIGEN_PI / 2), Scalar(-EIGEN_PI / 2));
  vamm::Twist<Scalar> reference_twist;
  reference_twist << 0.05, -0.02, 0.0, 0.0, 0.0, 0.1;
  vamm::Wrench<Scalar> wrench;
  wrench << 12.0, -6.0, 3.0, 0.8, -0.4, 0.3;
  Scalar dt = 1e-3;
  vamm::Admittance<GainLaw_> admittance(paper_parameters(static_cast<const GainLaw_*>(nullptr)), reference);
  vamm::Status status = vamm::Status::Ok;
  const vamm::bench::AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(reference);
    benchmark::DoNotOptimize(wrench);
    benchmark::DoNotOptimize(dt);
    status = admittance.step(reference, reference_twist, wrench, dt);
    benchmark::DoNotOptimize(admittance.compliant_pose());
    benchmark::DoNotOptimize(admittance.compliant_twist());
  }
  probe.report(state, vamm::bench::Role::Ours);
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

}  // namespace

BENCHMARK_TEMPLATE(BM_AdmittanceStep, vamm::FixedGains<double>)->Name("BM_AdmittanceStep/fixed");
BENCHMARK_TEMPLATE(BM_AdmittanceStep, vamm::VariableGains<double>)->Name("BM_AdmittanceStep/variable");
BENCHMARK_TEMPLATE(BM_AdmittanceStep, vamm::EnergyTankGains<double>)->Name("BM_AdmittanceStep/tank");
