// The full 1 kHz cycle on the Gen3 mecanum WMM (10 coordinates, 11 inputs): kinematics and Jacobian,
// the variable 6-DoF admittance (eq. 10-17, 22), the PD task velocities (eq. 9) and eq. 6 with
// adaptive damping on both levels and velocity limits. Compare with BM_KdlPinvNso/wmm, which does
// less (one pseudo-inverse and a joint-centring null-space task) on the same robot. /wmm_conditioned adds
// the arm-conditioning level (ArmConditioning: the log-manipulability gradient, projected by N_2);
// /wmm_joint_limits the joint position limits' velocity bounds (JointPositionLimits, far from the stops
// here) with saturation in the null space; the reference 1 cm ahead asks for 0.4 m/s at the tracking
// gain of 40, beyond the joints' limits, so three inputs are held (one re-solve of both levels each).
#include "bench_support.hpp"
#include "fixture.hpp"
#include "vamm/controller.hpp"

namespace {

using Controller = vamm::Controller<vamm::bench::Wmm, vamm::VariableGains<double>, 2>;

void run_controller_step(benchmark::State& state, double conditioning_gain, bool joint_limits = false) {
  vamm::bench::Wmm wmm = vamm::bench::make_wmm();
  Eigen::Matrix<double, vamm::bench::kWmmCoordinates, 1> q = vamm::bench::wmm_test_configuration();
  if (!vamm::ok(wmm.update(q))) return state.SkipWithError("update failed");
  Controller::Config config;
  config.admittance = vamm::paper_variable_parameters<double>();
  config.arm_conditioning.gain = conditioning_gain;
  if (joint_limits) {
    config.joint_limits.deceleration = 2.0;
    config.joint_limits.margin = 0.1;
    config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  }
  Controller controller(wmm, config);

  // The EE reference a little ahead of the tool and turned by a few degrees, moving; a door push.
  vamm::Pose<double> reference;
  reference.position = wmm.ee_pose().translation() + Eigen::Vector3d(0.01, -0.005, 0.003);
  reference.orientation =
      Eigen::Quaterniond(wmm.ee_pose().linear()) * vamm::from_euler_xyz(0.02, -0.03, 0.05);
  controller.reset(reference);
  vamm::Twist<double> reference_twist = vamm::bench::ee_test_twist();
  vamm::Wrench<double> wrench;
  wrench << 12.0, -6.0, 3.0, 0.8, -0.4, 0.3;
  Eigen::Vector2d base_reference = q.head<2>() + Eigen::Vector2d(0.02, 0.01);
  Eigen::Vector2d base_rate(0.1, -0.05);
  double dt = 1e-3;
  vamm::Status status = vamm::Status::Ok;
  const vamm::bench::AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(wrench);
    benchmark::DoNotOptimize(reference);
    benchmark::DoNotOptimize(dt);
    status = controller.step(q, wrench, reference, reference_twist, base_reference, base_rate, dt);
    benchmark::DoNotOptimize(controller.command().data());
  }
  probe.report(state, vamm::bench::Role::Ours);
  state.counters["held"] = controller.report().resolution.held_inputs;
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

void BM_ControllerStep_wmm(benchmark::State& state) { run_controller_step(state, 0.0); }
void BM_ControllerStep_conditioned(benchmark::State& state) { run_controller_step(state, 2.0); }
void BM_ControllerStep_joint_limits(benchmark::State& state) { run_controller_step(state, 0.0, true); }

}  // namespace

BENCHMARK(BM_ControllerStep_wmm)->Name("BM_ControllerStep/wmm");
BENCHMARK(BM_ControllerStep_conditioned)->Name("BM_ControllerStep/wmm_conditioned");
BENCHMARK(BM_ControllerStep_joint_limits)->Name("BM_ControllerStep/wmm_joint_limits");
