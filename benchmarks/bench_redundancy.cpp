// Redundancy resolution on the 10-coordinate, 11-input mobile manipulator. Ours: eq. 6 with adaptive
// damping on both levels and velocity limits (the base task x, y below the EE task), and the plain
// single-task pseudo-inverse of J_q. Peers on the 10-joint KDL chain of the same robot (base x, y,
// yaw as joints, then the Gen3 from the same URDF): ChainIkSolverVel_pinv_nso (pseudo-inverse by
// SVD plus a null-space joint-centring task) and ChainIkSolverVel_wdls (weighted damped least
// squares), and a plain Eigen::JacobiSVD pseudo-inverse as the naive reference. The peers compute
// their Jacobian inside CartToJnt, so every case here includes the kinematics except
// BM_Prioritized/wmm, which times the resolution alone.
#include <Eigen/SVD>
#include <kdl/chainiksolvervel_pinv_nso.hpp>
#include <kdl/chainiksolvervel_wdls.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <string>

#include "bench_support.hpp"
#include "fixture.hpp"
#include "kdl_peer.hpp"
#include "vamm/redundancy.hpp"

namespace {

using vamm::bench::AllocationProbe;
using vamm::bench::Role;
using vamm::bench::Wmm;
constexpr int kCoordinates = vamm::bench::kWmmCoordinates;
constexpr int kInputs = vamm::bench::kWmmInputs;
using CoordinateVector = Eigen::Matrix<double, kCoordinates, 1>;
// Damping of the wdls peer when it is timed (the paper's order of magnitude for lambda).
constexpr double kWdlsLambda = 0.05;

KDL::Chain kdl_wmm_chain() {
  return vamm::bench::kdl_wmm_chain(vamm::bench::gen3_urdf_path(), vamm::bench::wmm_mount_translation(),
                                    vamm::bench::kWmmMountYaw);
}

KDL::Twist to_kdl_twist(const Eigen::Matrix<double, 6, 1>& twist) {
  return KDL::Twist(KDL::Vector(twist(0), twist(1), twist(2)), KDL::Vector(twist(3), twist(4), twist(5)));
}

// The resolution the controller runs: EE task (6 rows) over the base position task (x, y).
vamm::PrioritizedResolution<double, kInputs> make_resolution(
    const Wmm& wmm, vamm::LimitHandling handling = vamm::LimitHandling::Scale) {
  vamm::PrioritizedResolutionConfig<double, kInputs> config;
  config.velocity_limits = wmm.input_velocity_limits();
  config.limit_handling = handling;
  return vamm::PrioritizedResolution<double, kInputs>(config);
}

// The test twist times `speedup` (1: within every limit), resolved as `handling` says; the held inputs
// of the last call are reported as a counter.
void prioritized(benchmark::State& state, double speedup, vamm::LimitHandling handling) {
  Wmm wmm = vamm::bench::make_wmm();
  if (!vamm::ok(wmm.update(vamm::bench::wmm_test_configuration())))
    return state.SkipWithError("update failed");
  auto resolution = make_resolution(wmm, handling);
  const Eigen::Matrix<double, 6, kInputs> jacobian = wmm.ee_jacobian();
  const Eigen::Matrix<double, 2, kInputs> base_jacobian = wmm.base_task_jacobian(vamm::kBasePositionTask);
  Eigen::Matrix<double, 6, 1> ee_twist = speedup * vamm::bench::ee_test_twist();
  Eigen::Vector2d base_velocity(0.1, -0.05);
  vamm::Status status = vamm::Status::Ok;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ee_twist);
    benchmark::DoNotOptimize(base_velocity);
    status = resolution.solve(jacobian, base_jacobian, ee_twist, base_velocity);
    benchmark::DoNotOptimize(resolution.result().velocity.data());
  }
  probe.report(state, Role::Ours);
  state.counters["held"] = resolution.result().held_inputs;
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

void BM_Prioritized_wmm(benchmark::State& state) { prioritized(state, 1.0, vamm::LimitHandling::Scale); }

// Eight times the test twist exceeds the joints' limits: scaled, and saturated in the null space (each
// held input costs one more solve of both levels).
void BM_PrioritizedScaled_wmm(benchmark::State& state) {
  prioritized(state, 8.0, vamm::LimitHandling::Scale);
}
void BM_PrioritizedSaturated_wmm(benchmark::State& state) {
  prioritized(state, 8.0, vamm::LimitHandling::SaturateInNullSpace);
}

// Ours, the same job as the peers below: kinematics and J_q at q, then J_q^+ x' (no damping needed at
// this pose: threshold 0).
void BM_SingleTaskPinv_wmm(benchmark::State& state) {
  Wmm wmm = vamm::bench::make_wmm();
  vamm::TaskStack<double, kCoordinates, 1> stack;
  CoordinateVector q = vamm::bench::wmm_test_configuration();
  Eigen::Matrix<double, 6, 1> ee_twist = vamm::bench::ee_test_twist();
  vamm::Status status = vamm::Status::Ok;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(ee_twist);
    status = wmm.update(q);
    stack.clear();
    if (vamm::ok(status)) status = stack.push(wmm.generalized_jacobian(), ee_twist, {});
    benchmark::DoNotOptimize(stack.velocity().data());
  }
  probe.report(state, Role::Ours);
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

void BM_KdlPinvNso_wmm(benchmark::State& state) {
  KDL::Chain chain;
  if (!vamm::bench::load_kdl_chain(state, chain, vamm::bench::kdl_wmm_chain,
                                   vamm::bench::wmm_mount_translation(), vamm::bench::kWmmMountYaw,
                                   vamm::kGen3ToolLength<double>))
    return;
  const CoordinateVector q_eigen = vamm::bench::wmm_test_configuration();
  // Joint centring towards the origin with unit weights, so that the null-space term is computed.
  KDL::JntArray centre(kCoordinates);
  KDL::JntArray weights(kCoordinates);
  weights.data.setOnes();
  KDL::ChainIkSolverVel_pinv_nso solver(chain, centre, weights);
  KDL::JntArray q = vamm::bench::to_kdl(q_eigen);
  KDL::Twist twist = to_kdl_twist(vamm::bench::ee_test_twist());
  KDL::JntArray rates(kCoordinates);
  int error = 0;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data);
    error |= solver.CartToJnt(q, twist, rates);
    benchmark::DoNotOptimize(rates.data.data());
  }
  probe.report(state, Role::Peer);
  if (error != KDL::SolverI::E_NOERROR) state.SkipWithError("ChainIkSolverVel_pinv_nso::CartToJnt failed");
}

void BM_KdlWdls_wmm(benchmark::State& state) {
  KDL::Chain chain;
  if (!vamm::bench::load_kdl_chain(state, chain, vamm::bench::kdl_wmm_chain,
                                   vamm::bench::wmm_mount_translation(), vamm::bench::kWmmMountYaw,
                                   vamm::kGen3ToolLength<double>))
    return;
  KDL::ChainIkSolverVel_wdls solver(chain);
  solver.setLambda(kWdlsLambda);
  KDL::JntArray q = vamm::bench::to_kdl(vamm::bench::wmm_test_configuration());
  KDL::Twist twist = to_kdl_twist(vamm::bench::ee_test_twist());
  KDL::JntArray rates(kCoordinates);
  int error = 0;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data);
    error |= solver.CartToJnt(q, twist, rates);
    benchmark::DoNotOptimize(rates.data.data());
  }
  probe.report(state, Role::Peer);
  if (error != KDL::SolverI::E_NOERROR) state.SkipWithError("ChainIkSolverVel_wdls::CartToJnt failed");
}

// The naive reference: our kinematics, then a fixed-size JacobiSVD of J_q and its pseudo-inverse solve.
void BM_EigenJacobiSvd_wmm(benchmark::State& state) {
  Wmm wmm = vamm::bench::make_wmm();
  CoordinateVector q = vamm::bench::wmm_test_configuration();
  Eigen::Matrix<double, 6, 1> ee_twist = vamm::bench::ee_test_twist();
  Eigen::JacobiSVD<Eigen::Matrix<double, 6, kCoordinates>> svd;
  CoordinateVector rates;
  vamm::Status status = vamm::Status::Ok;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    benchmark::DoNotOptimize(ee_twist);
    status = wmm.update(q);
    svd.compute(wmm.generalized_jacobian(), Eigen::ComputeFullU | Eigen::ComputeFullV);
    rates = svd.solve(ee_twist);
    benchmark::DoNotOptimize(rates.data());
  }
  probe.report(state, Role::Peer);
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

// J_q of the mobile manipulator equals the Jacobian of the 10-joint KDL chain.
std::string check_wmm_jacobian() {
  Wmm wmm = vamm::bench::make_wmm();
  const CoordinateVector q = vamm::bench::wmm_test_configuration();
  if (!vamm::ok(wmm.update(q))) return "MobileManipulator::update failed";
  const KDL::Chain chain = kdl_wmm_chain();
  KDL::ChainJntToJacSolver solver(chain);
  KDL::Jacobian jacobian(kCoordinates);
  if (solver.JntToJac(vamm::bench::to_kdl(q), jacobian) != KDL::SolverI::E_NOERROR) return "JntToJac failed";
  const double difference = vamm::bench::max_abs_difference(wmm.generalized_jacobian(), jacobian.data);
  if (!(difference < 1e-12)) return "J_q differs from KDL's by " + std::to_string(difference);
  return {};
}

// The single-task pseudo-inverse solutions of all four agree at the well-conditioned test pose.
std::string check_wmm_pseudo_inverse() {
  Wmm wmm = vamm::bench::make_wmm();
  const CoordinateVector q_eigen = vamm::bench::wmm_test_configuration();
  const Eigen::Matrix<double, 6, 1> twist_eigen = vamm::bench::ee_test_twist();
  if (!vamm::ok(wmm.update(q_eigen))) return "MobileManipulator::update failed";
  vamm::TaskStack<double, kCoordinates, 1> stack;
  if (!vamm::ok(stack.push(wmm.generalized_jacobian(), twist_eigen, {}))) return "TaskStack::push failed";
  const CoordinateVector ours = stack.velocity();

  const KDL::Chain chain = kdl_wmm_chain();
  const KDL::JntArray q = vamm::bench::to_kdl(q_eigen);
  const KDL::Twist twist = to_kdl_twist(twist_eigen);
  // The centring task of pinv_nso aims at q itself, so its null-space term vanishes.
  KDL::JntArray weights(kCoordinates);
  weights.data.setOnes();
  KDL::ChainIkSolverVel_pinv_nso nso(chain, q, weights);
  KDL::JntArray nso_rates(kCoordinates);
  if (nso.CartToJnt(q, twist, nso_rates) != KDL::SolverI::E_NOERROR) return "pinv_nso CartToJnt failed";
  KDL::ChainIkSolverVel_wdls wdls(chain);
  wdls.setLambda(0.0);
  KDL::JntArray wdls_rates(kCoordinates);
  if (wdls.CartToJnt(q, twist, wdls_rates) != KDL::SolverI::E_NOERROR) return "wdls CartToJnt failed";
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, kCoordinates>> svd(
      wmm.generalized_jacobian(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  const CoordinateVector reference = svd.solve(twist_eigen);

  const double tolerance = 1e-9 * (1.0 + reference.norm());
  const struct {
    const char* name;
    CoordinateVector rates;
  } peers[] = {{"KDL pinv_nso", nso_rates.data}, {"KDL wdls", wdls_rates.data}, {"JacobiSVD", reference}};
  for (const auto& peer : peers) {
    const double difference = vamm::bench::max_abs_difference(ours, peer.rates);
    if (!(difference < tolerance))
      return std::string(peer.name) + " differs by " + std::to_string(difference);
  }
  // And the solution does what it should: J_q q' = x'.
  const double residual = (wmm.generalized_jacobian() * ours - twist_eigen).cwiseAbs().maxCoeff();
  if (!(residual < 1e-12)) return "J_q q' - x' = " + std::to_string(residual);
  return {};
}

const bool jacobian_check = vamm::bench::add_cross_check("wmm J_q: vamm vs KDL", check_wmm_jacobian);
const bool pinv_check = vamm::bench::add_cross_check("wmm J_q^+ x': vamm vs KDL pinv_nso, wdls, JacobiSVD",
                                                     check_wmm_pseudo_inverse);

}  // namespace

BENCHMARK(BM_Prioritized_wmm)->Name("BM_Prioritized/wmm");
BENCHMARK(BM_PrioritizedScaled_wmm)->Name("BM_Prioritized/wmm_scaled");
BENCHMARK(BM_PrioritizedSaturated_wmm)->Name("BM_Prioritized/wmm_saturated");
BENCHMARK(BM_SingleTaskPinv_wmm)->Name("BM_SingleTaskPinv/wmm");
BENCHMARK(BM_KdlPinvNso_wmm)->Name("BM_KdlPinvNso/wmm");
BENCHMARK(BM_KdlWdls_wmm)->Name("BM_KdlWdls/wmm");
BENCHMARK(BM_EigenJacobiSvd_wmm)->Name("BM_EigenJacobiSvd/wmm");
