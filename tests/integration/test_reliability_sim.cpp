// Numeric garbage given to the harness: every setter answers Status::NonFiniteInput, the robot is held
// still (servo targets zero) or the world keeps its previous wrench, nothing reaches MuJoCo, and the
// next good input acts as if the bad one never came. Bad options are configuration errors
// (vamm::Error, std::invalid_argument) naming the scene file and the field.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "vamm/error.hpp"
#include "vamm/sim/simulation.hpp"

namespace {

using vamm::Status;
using vamm::sim::ArmVector;
using vamm::sim::Simulation;
using vamm::sim::Vector3;
using vamm::sim::Vector6;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result = vamm::sim::SimulationOptions::ideal();
  result.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return result;
}

void run(Simulation& sim, int cycles) {
  for (int k = 0; k < cycles; ++k) sim.step();
}

}  // namespace

TEST_CASE("a non-finite base rate target stops the base; the next good target drives it again") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  REQUIRE(sim.set_base_rates(Vector3(0.2, 0.0, 0.0)) == Status::Ok);
  run(sim, 500);
  REQUIRE(sim.base_rates()(0) == Approx(0.2).margin(0.005));

  CHECK(sim.set_base_rates(Vector3(kNaN, 0.0, 0.0)) == Status::NonFiniteInput);
  run(sim, 500);  // the servos bring the base to rest: half a second is many of their time constants
  CHECK(sim.base_rates().norm() < 0.005);
  CHECK(sim.base_pose().allFinite());

  CHECK(sim.set_base_rates(Vector3(0.0, 0.1, 0.0)) == Status::Ok);
  run(sim, 500);
  CHECK(sim.base_rates()(1) == Approx(0.1).margin(0.005));
}

TEST_CASE("a non-finite arm velocity target holds the arm; the next good target is tracked") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  ArmVector moving = ArmVector::Constant(0.2);
  REQUIRE(sim.set_arm_velocities(moving) == Status::Ok);
  run(sim, 300);
  REQUIRE((sim.arm_velocities() - moving).cwiseAbs().maxCoeff() < 0.01);

  ArmVector bad = moving;
  bad(3) = kInf;
  CHECK(sim.set_arm_velocities(bad) == Status::NonFiniteInput);
  run(sim, 300);
  CHECK(sim.arm_velocities().cwiseAbs().maxCoeff() < 0.01);
  CHECK(sim.arm_positions().allFinite());

  CHECK(sim.set_arm_velocities(-moving) == Status::Ok);
  run(sim, 300);
  CHECK((sim.arm_velocities() + moving).cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("a non-finite WMM command holds base and arm alike") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  const auto base = sim.mecanum_base();
  Eigen::Matrix<double, 11, 1> v = Eigen::Matrix<double, 11, 1>::Constant(0.2);
  REQUIRE(sim.command(base, v) == Status::Ok);
  run(sim, 300);
  REQUIRE(sim.base_rates().norm() > 0.01);
  v(0) = kNaN;  // one wheel only: the arm stops too, a half-valid command is not executed
  CHECK(sim.command(base, v) == Status::NonFiniteInput);
  run(sim, 500);
  CHECK(sim.base_rates().norm() < 0.005);
  CHECK(sim.arm_velocities().cwiseAbs().maxCoeff() < 0.01);
}

TEST_CASE("a non-finite external wrench is refused and the previous one stays applied") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  Vector6 push = Vector6::Zero();
  push(0) = 5.0;
  REQUIRE(sim.apply_tool_wrench(push) == Status::Ok);
  run(sim, 10);
  Vector6 bad = push;
  bad(4) = kNaN;
  CHECK(sim.apply_tool_wrench(bad) == Status::NonFiniteInput);
  run(sim, 10);
  CHECK(sim.measurement().applied_wrench.isApprox(push));
  CHECK(sim.measurement().true_wrench.allFinite());
}

TEST_CASE("options that do not fit the scene are configuration errors naming the file and field") {
  vamm::sim::SimulationOptions bad = options();
  bad.control_period = 0.00123;  // not a whole number of 0.5 ms or 1 ms physics steps
  try {
    Simulation sim(vamm::sim::SceneSpec::hand_guiding(), bad);
    FAIL("accepted control_period = 0.00123");
  } catch (const vamm::Error& e) {
    const std::string message = e.what();
    CHECK_THAT(message, Catch::Matchers::Contains("control_period = 0.00123"));
    CHECK_THAT(message, Catch::Matchers::Contains(bad.models_dir));
  }
  bad = options();
  bad.torque_noise.delay_cycles = -1;
  CHECK_THROWS_AS(Simulation(vamm::sim::SceneSpec::hand_guiding(), bad), std::invalid_argument);
}
