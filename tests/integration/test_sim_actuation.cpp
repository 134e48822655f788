// Commands reach the robot through physical servos: the base follows wheel speeds as the integral of
// G(q_b) v_b predicts (with the lag and force limit of its servos), the arm tracks joint velocities
// within the Gen3's velocity and effort limits.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>

#include "vamm/sim/simulation.hpp"

namespace {

using vamm::sim::Simulation;

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result;
  result.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return result;
}

// Fourth-order Runge-Kutta of the kinematic model q_b' = G(q_b) v_b (the prediction, no dynamics).
template <typename Base>
Eigen::Vector3d integrate_base(const Base& base, Eigen::Vector3d q_b, const Eigen::Vector4d& wheels,
                               double duration, int steps) {
  const double h = duration / steps;
  for (int i = 0; i < steps; ++i) {
    const Eigen::Vector3d k1 = base.G(q_b) * wheels;
    const Eigen::Vector3d k2 = base.G(Eigen::Vector3d(q_b + h / 2 * k1)) * wheels;
    const Eigen::Vector3d k3 = base.G(Eigen::Vector3d(q_b + h / 2 * k2)) * wheels;
    const Eigen::Vector3d k4 = base.G(Eigen::Vector3d(q_b + h * k3)) * wheels;
    q_b += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return q_b;
}

}  // namespace

TEST_CASE("the planar base follows commanded wheel speeds as the integral of G(q_b) v_b predicts") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  const vamm::MecanumBase<double> base = sim.mecanum_base();
  // Forward 0.3 m/s, left 0.1 m/s, turning at 0.25 rad/s: a curved, crabbing path.
  const Eigen::Vector4d wheels = base.inputs_from_body_rates_matrix() * Eigen::Vector3d(0.3, 0.1, 0.25);
  Eigen::Matrix<double, 11, 1> v = Eigen::Matrix<double, 11, 1>::Zero();
  v.head<4>() = wheels;

  const double duration = 4.0;
  double worst = 0.0;
  for (int k = 1; k <= 4000; ++k) {
    sim.command(base, v);
    sim.step();
    if (k % 500 == 0) {
      const Eigen::Vector3d predicted = integrate_base(base, Eigen::Vector3d::Zero(), wheels, k * 0.001, k);
      worst = std::max(worst, (sim.base_pose().head<2>() - predicted.head<2>()).norm());
    }
  }
  // The servos lag by about m / kv = 59 / 4000 s (15 ms: 5 mm at 0.32 m/s) and the yaw servo by
  // I / kv = 4.77 / 300 s (the arm swaying on its servos adds to it): the yaw trails by under 0.01 rad,
  // a physical, bounded tracking error.
  CHECK(worst > 0.002);
  CHECK(worst < 0.015);
  // In steady state the rates are G(q_b) v_b, up to the lag of the turning velocity vector (v w tau).
  const Eigen::Vector3d commanded = base.G(sim.base_pose()) * wheels;
  CHECK((sim.base_rates() - commanded).norm() < 0.01 * commanded.norm());
  const Eigen::Vector3d final_prediction =
      integrate_base(base, Eigen::Vector3d::Zero(), wheels, duration, 4000);
  CHECK(sim.base_pose()(2) == Approx(final_prediction(2)).margin(0.01));
}

TEST_CASE("a base command beyond the servo force limit accelerates the WMM at F_max / m") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  const double mass =
      sim.physics().model()->body_subtreemass[mj_name2id(sim.physics().model(), mjOBJ_BODY, "mobile_base")];
  sim.set_base_rates(Eigen::Vector3d(2.0, 0.0, 0.0));
  for (int k = 0; k < 50; ++k) sim.step();
  // 300 N on about 59 kg; the arm's own servos hold it upright against the acceleration.
  CHECK(sim.base_rates()(0) / 0.05 == Approx(300.0 / mass).epsilon(0.03));
  CHECK(sim.base_forces()(0) == Approx(300.0));
}

TEST_CASE("commanded arm joint velocities are tracked, clamped at the Gen3 velocity limits") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  vamm::sim::ArmVector command;
  command << 0.3, -0.2, 0.25, 0.3, -0.4, 0.35, 0.5;
  sim.set_arm_velocities(command);
  const vamm::sim::ArmVector start = sim.arm_positions();
  for (int k = 0; k < 1000; ++k) sim.step();
  // The model-based feedforward carries the weight up to the model's errors (5 % mass, 5 mm): the
  // servos then leave a velocity error of (gravity error) / kv, a few thousandths of a rad/s.
  CHECK((sim.arm_velocities() - command).cwiseAbs().maxCoeff() < 0.01);
  // The position is the integral of the command minus the servo lag (inertia / kv, tens of ms).
  CHECK((sim.arm_positions() - start - command * 1.0).cwiseAbs().maxCoeff() < 0.03);

  vamm::sim::ArmVector too_fast = vamm::sim::ArmVector::Constant(3.0);
  sim.set_arm_velocities(too_fast);
  for (int k = 0; k < 300; ++k) sim.step();
  vamm::sim::ArmVector limits;
  limits << 1.3963, 1.3963, 1.3963, 1.3963, 1.2218, 1.2218, 1.2218;
  CHECK((sim.arm_velocities() - limits).cwiseAbs().maxCoeff() < 0.02);
}

TEST_CASE("arm drive torques never exceed the Gen3 effort limits") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  vamm::sim::Vector6 push = vamm::sim::Vector6::Zero();
  push << 0.0, 0.0, -400.0, 0.0, 0.0, 0.0;  // far beyond what the arm can hold
  sim.apply_tool_wrench(push);
  vamm::sim::ArmVector effort;
  effort << 39, 39, 39, 39, 9, 9, 9;
  double largest_ratio = 0.0;
  for (int k = 0; k < 200; ++k) {
    sim.step();
    largest_ratio = std::max(largest_ratio, sim.arm_torques().cwiseAbs().cwiseQuotient(effort).maxCoeff());
  }
  CHECK(largest_ratio == Approx(1.0).epsilon(1e-9));
}
