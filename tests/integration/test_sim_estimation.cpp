// A known wrench applied to the tool (xfrc_applied) is read back by the converted wrist sensor and by
// the joint-torque estimator, in the DESIGN.md convention and sign; exactly with an ideal robot model and
// MuJoCo's accelerations, and to a stated error with estimated accelerations and with the default
// model errors and sensor noise (compared with the paper's Table 3).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "vamm/sim/simulation.hpp"

namespace {

using vamm::sim::Simulation;
using vamm::sim::Vector6;

vamm::sim::SimulationOptions with_models(vamm::sim::SimulationOptions options) {
  options.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return options;
}

Vector6 test_wrench() {
  Vector6 wrench;
  wrench << 10.0, -6.0, 8.0, 0.5, -0.3, 0.2;
  return wrench;
}

// A joint-space position hold on top of the velocity servos, as a controller would close it.
void hold(Simulation& sim, const vamm::sim::ArmVector& target) {
  sim.set_arm_velocities(5.0 * (target - sim.arm_positions()));
}

}  // namespace

TEST_CASE("with an ideal model and MuJoCo's accelerations the estimate is the applied wrench to 1e-6") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), with_models(vamm::sim::SimulationOptions::ideal()));
  const vamm::sim::ArmVector start = sim.arm_positions();
  sim.apply_tool_wrench(test_wrench());
  double worst = 0.0;
  for (int k = 0; k < 1500; ++k) {
    // Move while pushed: the identity must hold in motion, not only at rest.
    vamm::sim::ArmVector target = start;
    target(0) += 0.2 * std::sin(2.0 * k * 0.001);
    target(3) += 0.2 * std::sin(3.0 * k * 0.001);
    hold(sim, target);
    sim.step();
    REQUIRE(sim.measurement().estimator_status == vamm::Status::Ok);
    REQUIRE(sim.measurement().applied_wrench == test_wrench());
    worst = std::max(worst, (sim.measurement().estimated_wrench - test_wrench()).cwiseAbs().maxCoeff());
  }
  CHECK(worst < 1e-6);
}

TEST_CASE("sensor and estimator read a push in the same convention and sign, and the tool yields along it") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), with_models(vamm::sim::SimulationOptions::ideal()));
  const vamm::sim::ArmVector start = sim.arm_positions();
  sim.apply_tool_wrench(test_wrench());
  for (int k = 0; k < 1500; ++k) {
    hold(sim, start);
    sim.step();
  }
  // Held still (the position loop has settled), the statically compensated sensor is exact too.
  const vamm::sim::Measurement& m = sim.measurement();
  INFO("sensor " << m.sensor_wrench.transpose() << "\nestimate " << m.estimated_wrench.transpose());
  CHECK((m.sensor_wrench - test_wrench()).cwiseAbs().maxCoeff() < 1e-3);
  CHECK((m.estimated_wrench - test_wrench()).cwiseAbs().maxCoeff() < 1e-6);

  // Unheld, the servos only damp: the tool gives way along the push (+x force: it moves +x).
  Simulation free(vamm::sim::SceneSpec::hand_guiding(), with_models(vamm::sim::SimulationOptions::ideal()));
  Vector6 push = Vector6::Zero();
  push(0) = 15.0;
  free.apply_tool_wrench(push);
  const double x0 = free.tool_pose().position.x();
  for (int k = 0; k < 300; ++k) free.step();
  CHECK(free.tool_pose().position.x() - x0 > 0.002);
  CHECK(free.measurement().estimated_wrench(0) == Approx(15.0).epsilon(1e-6));
  CHECK(free.measurement().sensor_wrench(0) == Approx(15.0).epsilon(0.02));
}

TEST_CASE("without external wrench everything reads zero: the tool's weight is removed") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), with_models(vamm::sim::SimulationOptions::ideal()));
  const vamm::sim::ArmVector start = sim.arm_positions();
  for (int k = 0; k < 500; ++k) {
    hold(sim, start);
    sim.step();
  }
  CHECK(sim.measurement().estimated_wrench.norm() < 1e-6);
  CHECK(sim.measurement().sensor_wrench.norm() < 1e-3);
  // The raw sensor does carry the 0.9 kg tool: 8.8 N.
  const mjData* d = sim.physics().data();
  const int adr =
      sim.physics().model()->sensor_adr[mj_name2id(sim.physics().model(), mjOBJ_SENSOR, "ft_force")];
  CHECK(Eigen::Map<const Eigen::Vector3d>(d->sensordata + adr).norm() == Approx(0.9 * 9.81).epsilon(1e-3));
}

namespace {

// Worst estimate error (force, torque) over a pushed motion, with accelerations from velocity differences.
std::pair<double, double> finite_difference_error(int integrator) {
  vamm::sim::SimulationOptions options = vamm::sim::SimulationOptions::ideal();
  options.acceleration = vamm::sim::AccelerationSource::FiniteDifference;
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), with_models(options));
  sim.physics().model()->opt.integrator = integrator;
  const vamm::sim::ArmVector start = sim.arm_positions();
  sim.apply_tool_wrench(test_wrench());
  double worst_force = 0.0, worst_torque = 0.0;
  for (int k = 0; k < 2000; ++k) {
    vamm::sim::ArmVector target = start;
    target(0) += 0.3 * std::sin(2.0 * k * 0.001);
    target(1) += 0.2 * std::sin(1.5 * k * 0.001);
    target(3) += 0.3 * std::sin(3.0 * k * 0.001);
    hold(sim, target);
    sim.step();
    if (k < 100) continue;  // the hold loop's start-up transient
    const Vector6 error = sim.measurement().estimated_wrench - test_wrench();
    worst_force = std::max(worst_force, error.head<3>().cwiseAbs().maxCoeff());
    worst_torque = std::max(worst_torque, error.tail<3>().cwiseAbs().maxCoeff());
  }
  return {worst_force, worst_torque};
}

}  // namespace

TEST_CASE("with accelerations from velocity differences the estimate errs by a stated amount") {
  // The scenes' semi-implicit Euler advances the robot's velocities by exactly h qacc (its joints have
  // no damping to treat implicitly), so (q'(t+h) - q'(t)) / h is MuJoCo's acceleration.
  const auto euler = finite_difference_error(mjINT_EULER);
  std::printf("finite-difference accelerations, Euler: worst estimate error %.3g N, %.3g N m\n", euler.first,
              euler.second);
  CHECK(euler.first < 1e-6);
  CHECK(euler.second < 1e-6);
  // MuJoCo's implicit integrator advances them by h (M + h D)^-1 f instead of h M^-1 f: with the servos'
  // kv in D, the differences then miss h kv q'' on every servo, a few tenths of a newton at the tool.
  const auto implicit = finite_difference_error(mjINT_IMPLICIT);
  std::printf("finite-difference accelerations, implicit: worst estimate error %.3g N, %.3g N m\n",
              implicit.first, implicit.second);
  CHECK(implicit.first > 0.05);
  CHECK(implicit.first < 1.0);
  CHECK(implicit.second < 0.2);
}

TEST_CASE("with the default model errors and sensor noise the error is of the order of the paper's Table 3") {
  // Table 3 (real Gen3 joint-torque estimate against an ATI Axia80): RMS 1.57, 1.79, 0.92 N and
  // 0.025-0.029 N m; maxima 5.33, 5.16, 2.41 N and 0.088-0.11 N m.
  double force_rms[3] = {0, 0, 0}, force_max[3] = {0, 0, 0}, torque_rms[3] = {0, 0, 0},
         torque_max[3] = {0, 0, 0};
  int samples = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    vamm::sim::SimulationOptions options;
    options.seed = seed;
    Simulation sim(vamm::sim::SceneSpec::hand_guiding(), with_models(options));
    const vamm::sim::ArmVector start = sim.arm_positions();
    vamm::sim::ArmVector residual_sum = vamm::sim::ArmVector::Zero();
    for (int k = 0; k < 3000; ++k) {
      // Tared in joint space over 0.1-0.3 s, before the push (joint 1 already turning slowly).
      if (k >= 100 && k < 300) residual_sum += sim.measurement().tau_model - sim.measurement().tau_sensor;
      if (k == 300) REQUIRE(sim.set_torque_offset(residual_sum / 200.0) == vamm::Status::Ok);
      // A push that comes and goes, as an operator's.
      const double t = k * 0.001;
      sim.apply_tool_wrench(test_wrench() * std::max(0.0, std::sin(double(EIGEN_PI) * (t - 0.5) / 2.0)));
      vamm::sim::ArmVector target = start;
      target(0) += 0.2 * std::sin(1.0 * t);
      hold(sim, target);
      sim.step();
      if (k < 300) continue;
      const Vector6 error = sim.measurement().estimated_wrench - sim.measurement().applied_wrench;
      for (int i = 0; i < 3; ++i) {
        force_rms[i] += error(i) * error(i);
        torque_rms[i] += error(3 + i) * error(3 + i);
        force_max[i] = std::max(force_max[i], std::abs(error(i)));
        torque_max[i] = std::max(torque_max[i], std::abs(error(3 + i)));
      }
      ++samples;
    }
  }
  for (int i = 0; i < 3; ++i) {
    force_rms[i] = std::sqrt(force_rms[i] / samples);
    torque_rms[i] = std::sqrt(torque_rms[i] / samples);
    std::printf("axis %c: force RMS %.2f N max %.2f N, torque RMS %.3f N m max %.3f N m\n", "xyz"[i],
                force_rms[i], force_max[i], torque_rms[i], torque_max[i]);
    // Not better than a real sensor could be (the errors are exercised), forces not worse than Table 3;
    // torques up to a few times Table 3 (at q0 joints 2, 4 and 6 turn about the world y axis, so their
    // noise and sensitivity errors alias into a torque about y).
    CHECK(force_rms[i] > 0.1);
    CHECK(force_rms[i] < 2.0);
    CHECK(force_max[i] < 5.5);
    CHECK(torque_rms[i] < 0.1);
    CHECK(torque_max[i] < 0.4);
  }
}
