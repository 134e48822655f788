// The closed-loop runner: the library's controller in the MuJoCo scene, driven by the joint-torque wrench
// estimate, in the paper's hand-guiding experiment (Sec. 4.3): an operator pushes the tool 20 mm along
// +x and lets go while the reference holds the initial pose.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "vamm/controller.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/sim/runner.hpp"

namespace {

using vamm::sim::Simulation;
using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;

Wmm model_of(const Simulation& sim) {
  const vamm::sim::WmmGeometry& g = sim.geometry();
  return Wmm(sim.mecanum_base(), vamm::gen3_chain<double>(g.tool_length),
             vamm::mount_from_xyz_yaw(g.mount_position.x(), g.mount_position.y(), g.mount_position.z(),
                                      g.mount_yaw));
}

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result;
  result.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return result;
}

struct Outcome {
  vamm::sim::TrialLog log;
  double peak_force = 0.0;
  double displacement = 0.0;
  double wall = 0.0;  // seconds run_trial took, timed around the call
};

template <typename Law>
Outcome hand_guiding_trial() {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  Wmm wmm = model_of(sim);
  REQUIRE(wmm.update(sim.q()) == vamm::Status::Ok);
  using Controller = vamm::Controller<Wmm, Law, 2>;
  Controller controller(wmm, typename Controller::Config{});
  const vamm::Pose<double> start = sim.tool_pose();
  controller.reset(start);
  sim.attach_operator(vamm::sim::Operator());  // 8000 N/m, 60 N s/m, 20 mm along +x, 1.95 s to 5.42 s

  vamm::sim::TrialReference hold;
  hold.ee = start;
  hold.base = sim.q().head<2>();
  vamm::sim::RunnerOptions run;
  run.duration = 8.0;
  Outcome outcome;
  const auto begin = std::chrono::steady_clock::now();
  outcome.log = vamm::sim::run_trial(
      sim, controller, [&](double, const Simulation&) { return hold; }, run);
  outcome.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  for (std::size_t i = 0; i < outcome.log.size(); ++i) {
    outcome.peak_force = std::max(outcome.peak_force, outcome.log.true_wrench[i].head<3>().norm());
    outcome.displacement = std::max(outcome.displacement, outcome.log.tool_pose[i](0) - start.position.x());
  }
  return outcome;
}

}  // namespace

TEST_CASE("a hand-guiding trial runs to the end and logs every cycle consistently") {
  const Outcome variable = hand_guiding_trial<vamm::VariableGains<double>>();
  const vamm::sim::TrialLog& log = variable.log;
  INFO(log.message);
  REQUIRE(log.status == vamm::Status::Ok);
  REQUIRE_FALSE(log.diverged);
  REQUIRE(log.size() == 8000);
  CHECK(log.time[1] - log.time[0] == Approx(0.001));
  CHECK(log.command[0].size() == 11);
  // The log's wrench is the operator's spring-damper force, and alpha rises while it pushes.
  const std::size_t pushing = 3500, idle = 1000;
  CHECK(log.true_wrench[pushing](0) > 2.0);
  CHECK(log.alpha[pushing](0) > log.alpha[idle](0) + 0.2);
  CHECK(log.stiffness[pushing](0) < log.stiffness[idle](0));
  CHECK(std::isnan(log.tank_energy[pushing]));
  // The tool yields along the push (+x), then returns to the held pose once the hand lets go.
  CHECK(variable.displacement > 0.01);
  CHECK(std::abs(log.tool_pose.back()(0) - log.reference_pose.back()(0)) < 0.003);
  CHECK(std::isinf(log.clearance.back()));
  // The loop's own timing: every part took time, and together no more than the call did around them.
  const vamm::sim::LoopTimes& times = log.times;
  CHECK(times.reference > 0.0);
  CHECK(times.controller > 0.0);
  CHECK(times.physics > 0.0);
  CHECK(times.logging > 0.0);
  CHECK(times.reference + times.controller + times.physics + times.logging <= variable.wall);
}

TEST_CASE("in the closed loop the variable law needs less force than the fixed one (Sec. 4.3)") {
  const Outcome fixed = hand_guiding_trial<vamm::FixedGains<double>>();
  const Outcome tank = hand_guiding_trial<vamm::EnergyTankGains<double>>();
  const Outcome variable = hand_guiding_trial<vamm::VariableGains<double>>();
  REQUIRE(fixed.log.status == vamm::Status::Ok);
  REQUIRE(tank.log.status == vamm::Status::Ok);
  REQUIRE(variable.log.status == vamm::Status::Ok);
  std::printf("peak operator force: fixed %.1f N, tank %.1f N, variable %.1f N (Table 4: 35.3, 15.4, 11.9)\n",
              fixed.peak_force, tank.peak_force, variable.peak_force);
  CHECK(variable.peak_force < 0.6 * fixed.peak_force);
  CHECK(variable.peak_force <= tank.peak_force + 0.5);
  CHECK_FALSE(std::isnan(tank.log.tank_energy[3000]));
}
