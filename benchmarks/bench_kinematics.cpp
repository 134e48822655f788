// Orientation error (eq. 8), the arm's forward kinematics with its geometric Jacobian against KDL's
// ChainJntToJacSolver on the chain built from the same URDF, and the mobile manipulator's kinematics.
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <string>

#include "bench_support.hpp"
#include "fixture.hpp"
#include "kdl_peer.hpp"
#include "vamm/gen3.hpp"
#include "vamm/manipulability.hpp"
#include "vamm/quaternion.hpp"

namespace {

using vamm::bench::AllocationProbe;
using vamm::bench::Role;

void BM_QuatError(benchmark::State& state) {
  Eigen::Quaterniond desired = vamm::from_euler_xyz(0.3, -0.2, 0.9);
  Eigen::Quaterniond actual = vamm::from_euler_xyz(0.25, -0.1, 1.0);
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(desired);
    benchmark::DoNotOptimize(actual);
    Eigen::Vector3d error = vamm::orientation_error(desired, actual);
    benchmark::DoNotOptimize(error);
  }
  probe.report(state, Role::Ours);
}

void BM_ChainJacobian_gen3(benchmark::State& state) {
  auto chain = vamm::gen3_chain<double>();
  Eigen::Matrix<double, 7, 1> q = vamm::bench::gen3_test_configuration();
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    const vamm::Status status = chain.update(q);
    benchmark::DoNotOptimize(status);
    benchmark::DoNotOptimize(chain.jacobian().data());
  }
  probe.report(state, Role::Ours);
  if (!vamm::ok(chain.update(q))) state.SkipWithError("Chain::update failed");
}

// The damped log-manipulability and its closed-form gradient (manipulability.hpp) from the Gen3's J.
void BM_LogManipulabilityGradient_gen3(benchmark::State& state) {
  auto chain = vamm::gen3_chain<double>();
  if (!vamm::ok(chain.update(vamm::bench::gen3_test_configuration())))
    return state.SkipWithError("Chain::update failed");
  Eigen::Matrix<double, 6, 7> jacobian = chain.jacobian();
  Eigen::Matrix<double, 7, 1> gradient;
  double value = 0.0;
  vamm::Status status = vamm::Status::Ok;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(jacobian);
    status = vamm::log_manipulability(jacobian, 0.02, value, gradient);
    benchmark::DoNotOptimize(value);
    benchmark::DoNotOptimize(gradient.data());
  }
  probe.report(state, Role::Ours);
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

// The kinematics part of the controller cycle: the arm, the base and J = [J_qb G, J_m] (eq. 1).
void BM_WmmKinematics_wmm(benchmark::State& state) {
  vamm::bench::Wmm wmm = vamm::bench::make_wmm();
  Eigen::Matrix<double, vamm::bench::kWmmCoordinates, 1> q = vamm::bench::wmm_test_configuration();
  vamm::Status status = vamm::Status::Ok;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q);
    status = wmm.update(q);
    benchmark::DoNotOptimize(wmm.ee_jacobian().data());
  }
  probe.report(state, Role::Ours);
  if (!vamm::ok(status)) state.SkipWithError(vamm::to_string(status));
}

void BM_KdlJacobian_gen3(benchmark::State& state) {
  KDL::Chain chain;
  if (!vamm::bench::load_kdl_chain(state, chain, vamm::bench::kdl_gen3_chain, vamm::kGen3ToolLength<double>))
    return;
  KDL::ChainJntToJacSolver solver(chain);
  KDL::JntArray q = vamm::bench::to_kdl(vamm::bench::gen3_test_configuration());
  KDL::Jacobian jacobian(chain.getNrOfJoints());
  int error = 0;
  const AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(q.data);
    error |= solver.JntToJac(q, jacobian);
    benchmark::DoNotOptimize(jacobian.data.data());
  }
  probe.report(state, Role::Peer);
  if (error != KDL::SolverI::E_NOERROR) state.SkipWithError("ChainJntToJacSolver::JntToJac failed");
}

// The same Jacobian from both libraries: rows [v; w] of the tool point in base axes.
std::string check_gen3_jacobian() {
  auto chain = vamm::gen3_chain<double>();
  const Eigen::Matrix<double, 7, 1> q = vamm::bench::gen3_test_configuration();
  if (!vamm::ok(chain.update(q))) return "Chain::update failed";
  const KDL::Chain kdl_chain = vamm::bench::kdl_gen3_chain(vamm::bench::gen3_urdf_path());
  KDL::ChainJntToJacSolver solver(kdl_chain);
  KDL::Jacobian jacobian(kdl_chain.getNrOfJoints());
  if (solver.JntToJac(vamm::bench::to_kdl(q), jacobian) != KDL::SolverI::E_NOERROR) return "JntToJac failed";
  const double difference = vamm::bench::max_abs_difference(chain.jacobian(), jacobian.data);
  if (!(difference < 1e-12)) return "Jacobians differ by " + std::to_string(difference);
  return {};
}

const bool registered = vamm::bench::add_cross_check("gen3 Jacobian: vamm vs KDL", check_gen3_jacobian);

}  // namespace

BENCHMARK(BM_QuatError);
BENCHMARK(BM_ChainJacobian_gen3)->Name("BM_ChainJacobian/gen3");
BENCHMARK(BM_LogManipulabilityGradient_gen3)->Name("BM_LogManipulabilityGradient/gen3");
BENCHMARK(BM_WmmKinematics_wmm)->Name("BM_WmmKinematics/wmm");
BENCHMARK(BM_KdlJacobian_gen3)->Name("BM_KdlJacobian/gen3");
