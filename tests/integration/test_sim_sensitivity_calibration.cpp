// The sensitivity calibration run in the simulator against the sensitivities the simulator drew for its
// sensors (its ground truth), and its effect on the wrench estimate under a push against the true wrench.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "vamm/sim/sensitivity_calibration.hpp"

namespace {

using vamm::sim::ArmVector;
using vamm::sim::Simulation;
using vamm::sim::Vector6;

Simulation default_sim(std::uint64_t seed) {
  vamm::sim::SimulationOptions options;
  options.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  options.seed = seed;
  return Simulation(vamm::sim::SceneSpec::hand_guiding(), options);
}

// Holds the paper's q0 under `push` for 1 s, tared in joint space at rest before it; the mean error of
// the estimate against the true wrench over the push's last 0.5 s.
Vector6 estimate_error_under_push(Simulation& sim, const Vector6& push) {
  const ArmVector q0 = sim.arm_positions();
  auto hold = [&](int cycles, Vector6* error_sum) {
    for (int i = 0; i < cycles; ++i) {
      sim.set_arm_velocities(20.0 * (q0 - sim.arm_positions()));
      sim.step();
      if (error_sum != nullptr && i >= cycles / 2)
        *error_sum += sim.measurement().estimated_wrench - sim.measurement().true_wrench;
    }
  };
  ArmVector residual = ArmVector::Zero();
  hold(300, nullptr);
  for (int i = 0; i < 300; ++i) {
    hold(1, nullptr);
    residual += sim.measurement().torque_residual;
  }
  REQUIRE(sim.set_torque_offset(residual / 300.0) == vamm::Status::Ok);
  sim.apply_tool_wrench(push);
  Vector6 error_sum = Vector6::Zero();
  hold(1000, &error_sum);
  return error_sum / 500.0;
}

}  // namespace

TEST_CASE("the calibration finds the sensitivities the simulator drew, within the noise's standard error") {
  const vamm::sim::SensitivityCalibrationPlan plan = vamm::sim::SensitivityCalibrationPlan::gen3();
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Simulation sim = default_sim(seed);
    const vamm::sim::Coordinates start = sim.q();
    const vamm::sim::SensitivityCalibrationResult result = vamm::sim::calibrate_torque_sensitivity(sim, plan);
    CAPTURE(seed, result.sensitivity.transpose(), sim.drawn_torque_sensitivity().transpose());
    // Every pair's change is the difference of two readings, each at least one instant of white noise:
    // sqrt(2) noise / (root sum of squares of the load's torques) bounds k's standard error (the rests,
    // averaged, weigh more and do better).
    for (int joint = 0; joint < 7; ++joint) {
      CHECK(result.identified[static_cast<std::size_t>(joint)]);
      CHECK(result.load_torque(joint) >= 3.0);
      const double noise = sim.options().torque_noise.noise_std(joint);
      const double standard_error_bound = std::sqrt(2.0) * noise / result.load_torque(joint);
      CHECK(std::abs(result.sensitivity(joint) - sim.drawn_torque_sensitivity()(joint)) <
            4.0 * standard_error_bound);
    }
    CHECK(result.load_torque(0) >= 100.0);  // the swing: 3 N m at its ends over 6000 instants
    CHECK(sim.torque_sensitivity() == result.sensitivity);  // set on the estimator
    CHECK((sim.q() - start).norm() == 0.0);                   // back where it started, mass off
    CHECK(sim.time() == 0.0);
    CHECK(sim.measurement().applied_wrench.isZero());
    CHECK(sim.tool_load_mass() == 0.0);
  }
}

TEST_CASE("without the swing, joint 1 is not identified and keeps sensitivity 1") {
  vamm::sim::SensitivityCalibrationPlan plan = vamm::sim::SensitivityCalibrationPlan::gen3();
  plan.swing_cycles = 0;
  Simulation sim = default_sim(2);
  const vamm::sim::SensitivityCalibrationResult result = vamm::sim::calibrate_torque_sensitivity(sim, plan);
  CHECK_FALSE(result.identified[0]);  // vertical axis: no weight loads it
  CHECK(result.sensitivity(0) == 1.0);
  CHECK(result.load_torque(0) < 0.01);
  for (std::size_t joint = 1; joint < 7; ++joint) CHECK(result.identified[joint]);
}

TEST_CASE("the calibration mass weighs on the joints as its wrench says, and comes off with reset") {
  // Ideal sensing: the sensors read the true torques, the model is exact. Hung at rest, 2 kg 0.1 m along
  // the tool's x changes the readings by -J^T [m g; (R r) x m g] plus the model's torques over the sag.
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), [] {
    vamm::sim::SimulationOptions options = vamm::sim::SimulationOptions::ideal();
    options.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
    return options;
  }());
  const ArmVector q0 = sim.arm_positions();
  auto settle = [&] {
    for (int i = 0; i < 1500; ++i) {
      sim.set_arm_velocities(20.0 * (q0 - sim.arm_positions()));
      sim.step();
    }
    return sim.measurement();
  };
  const vamm::sim::Measurement unloaded = settle();
  const vamm::sim::Vector3 offset(0.1, 0.0, 0.0);
  sim.set_tool_load(2.0, offset);
  CHECK(sim.tool_load_mass() == 2.0);
  const vamm::sim::Measurement loaded = settle();
  const vamm::sim::Vector3 force(0.0, 0.0, -2.0 * 9.81);
  Vector6 weight;
  weight << force, (sim.tool_pose().orientation.toRotationMatrix() * offset).cross(force);
  const ArmVector expected = loaded.tau_model - unloaded.tau_model - loaded.jacobian.transpose() * weight;
  CAPTURE(expected.transpose(), (loaded.tau_sensor - unloaded.tau_sensor).transpose());
  CHECK((loaded.tau_sensor - unloaded.tau_sensor - expected).cwiseAbs().maxCoeff() < 1e-3);
  CHECK(expected.cwiseAbs().maxCoeff() > 2.0);
  CHECK(loaded.true_wrench.isZero());  // a known load, not the environment's
  // Below the wrist sensor, which reads it as a load on the tool: MuJoCo's own sensor, converted.
  CAPTURE(loaded.sensor_wrench.transpose(), weight.transpose());
  CHECK((loaded.sensor_wrench - weight).cwiseAbs().maxCoeff() < 1e-3);
  CHECK(unloaded.sensor_wrench.cwiseAbs().maxCoeff() < 1e-3);
  sim.reset();
  CHECK(sim.tool_load_mass() == 0.0);
  CHECK_THROWS_WITH(sim.set_tool_load(-1.0, offset), Catch::Contains("mass = -1"));
}

TEST_CASE("calibrated, the estimate of a push misreads its torque less than uncalibrated") {
  // A 20 N push with 1 N m about y at the paper's q0, a pose the plan does not hold: the shoulder carries
  // 10-15 N m of it, whose 2 % sensitivity error the uncalibrated estimate turns into tool torque.
  Vector6 push;
  push << 12.0, -8.0, 14.0, 0.3, 1.0, -0.4;
  double calibrated_torque_error = 0.0, uncalibrated_torque_error = 0.0;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    Simulation calibrated = default_sim(seed);
    Simulation uncalibrated = default_sim(seed);
    vamm::sim::calibrate_torque_sensitivity(calibrated, vamm::sim::SensitivityCalibrationPlan::gen3());
    calibrated_torque_error += estimate_error_under_push(calibrated, push).tail<3>().norm();
    uncalibrated_torque_error += estimate_error_under_push(uncalibrated, push).tail<3>().norm();
  }
  CAPTURE(calibrated_torque_error / 3.0, uncalibrated_torque_error / 3.0);
  CHECK(calibrated_torque_error < 0.5 * uncalibrated_torque_error);
}

TEST_CASE("a bad calibration plan is refused, naming the field, and a wrong mass fails the fit") {
  Simulation sim = default_sim(1);
  vamm::sim::SensitivityCalibrationPlan plan = vamm::sim::SensitivityCalibrationPlan::gen3();
  plan.mass = 0.0;
  CHECK_THROWS_WITH(vamm::sim::calibrate_torque_sensitivity(sim, plan), Catch::Contains("mass = 0"));
  plan = vamm::sim::SensitivityCalibrationPlan::gen3();
  plan.poses.clear();
  CHECK_THROWS_WITH(vamm::sim::calibrate_torque_sensitivity(sim, plan), Catch::Contains("poses is empty"));
  // A bound tighter than the drawn sensitivities' errors refuses them, as it would a wrong mass.
  plan = vamm::sim::SensitivityCalibrationPlan::gen3();
  plan.fit.max_sensitivity_error = 1e-5;
  CHECK_THROWS_WITH(vamm::sim::calibrate_torque_sensitivity(sim, plan),
                    Catch::Contains("max_sensitivity_error"));
  CHECK(sim.torque_sensitivity() == ArmVector::Ones());  // nothing set
  vamm::sim::ArmVector bad = ArmVector::Ones();
  bad(2) = -1.0;
  CHECK_THROWS_WITH(sim.set_torque_sensitivity(bad), Catch::Contains("torque_sensitivity = -1"));
}

TEST_CASE("a pose that puts the tool against the scene is refused, naming it, and the simulation is kept") {
  // A box under the tool at the plan's first pose (the paper's q0, the wrist turned): its readings would
  // book the contact's force as the sensors' error.
  vamm::sim::SimulationOptions options;
  options.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  Simulation free_space(vamm::sim::SceneSpec::hand_guiding(), options);
  const vamm::sim::Vector3 tool = free_space.tool_pose().position;
  vamm::sim::SceneSpec scene = vamm::sim::SceneSpec::hand_guiding();
  scene.obstacles.push_back(vamm::sim::BoxObstacle{tool.x(), tool.y(), 0.0, 0.2, 0.2, tool.z() + 0.02});
  Simulation sim(scene, options);
  const vamm::sim::Coordinates start = sim.q();
  const vamm::sim::SensitivityCalibrationPlan plan = vamm::sim::SensitivityCalibrationPlan::gen3();
  CHECK_THROWS_WITH(vamm::sim::calibrate_torque_sensitivity(sim, plan),
                    Catch::Contains("poses[0] puts the tool in contact with the scene"));
  CHECK(sim.q() == start);
  CHECK(sim.time() == 0.0);
  CHECK(sim.measurement().applied_wrench.isZero());
  CHECK(sim.torque_sensitivity() == ArmVector::Ones());
}
