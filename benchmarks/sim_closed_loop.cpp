// Simulation speed of a real door trial (Sec. 4.3) with everything in the loop, on one core: the door
// scene (MuJoCo 2.2, the mecanum WMM, the latched door, the box of scenario 1), each 1 ms cycle the
// door sequencer's references (phases A-E, the base path around the mapped box, the EE carried to the
// observed handle), the simulated joint-torque wrench estimate, the full controller (variable
// admittance, eq. 9, eq. 6, base rows x, y, theta) and the servos, from the start until the door is
// open (sim/include/vamm/sim/door_trial.hpp, the experiment's defaults). The real-time factor is the
// trial's simulated length over its wall-clock time.
//
// Then where that time goes, as the trial's own loop timed it (TrialLog::times, vamm/sim/runner.hpp):
// the physics and measurement (Simulation::step, which includes the robot's model torques and the
// wrench estimator), the controller, the sequencer's references (with perception and the tares) and
// the logging; the rest of the wall time is the trial's setup, the loop and the clock reads.
// Each figure is from the fastest of --repetitions=N runs (3). --seconds=S also times the older
// swaying-reference loop for S simulated seconds (the EE reference sways +-3 cm along x at 0.5 Hz, the
// base holds), reported beside. --out writes JSON for performance_table.py. Exits non-zero if the door
// trial fails or the sway loop loses its reference.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <string>

#include "vamm/sim/door_trial.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using vamm::sim::DoorTrialConfig;
using vamm::sim::Simulation;
using Wmm = vamm::sim::DoorTrialModel;

double seconds_since(Clock::time_point begin) {
  return std::chrono::duration<double>(Clock::now() - begin).count();
}

// This process's CPU time: on a loaded machine the wall clock also counts the other processes' turns on
// the core, the CPU time only this one's (the loop is single-threaded).
double cpu_seconds() { return double(std::clock()) / double(CLOCKS_PER_SEC); }

Simulation door_scene() {
  vamm::sim::SimulationOptions options;
  options.seed = 1;
  return Simulation(vamm::sim::door_trial_scene(Eigen::Vector2d(0.7, -0.35)), options);
}

// The swaying-reference loop (no sequencer), for comparison with earlier results.
bool sway(double simulated_seconds, double& wall) {
  Simulation simulation;
  simulation.reset(Simulation::paper_q0());
  Wmm wmm = vamm::sim::door_trial_model(simulation, DoorTrialConfig().wheel_rim_speed_limit);
  const vamm::sim::Coordinates q0 = simulation.measurement().q;
  if (!vamm::ok(wmm.update(q0))) return false;
  using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>, 2>;
  Controller controller(wmm, Controller::Config{});
  const vamm::Pose<double> start{wmm.ee_pose().translation(), Eigen::Quaterniond(wmm.ee_pose().linear())};
  controller.reset(start);
  const Eigen::Vector2d base_reference = q0.head<2>();
  const double dt = simulation.control_period();
  const double omega = 2.0 * double(EIGEN_PI) * 0.5;
  const double amplitude = 0.03;
  const long cycles = std::lround(simulated_seconds / dt);
  const auto begin = Clock::now();
  for (long k = 0; k < cycles; ++k) {
    const double t = double(k) * dt;
    vamm::Pose<double> reference = start;
    reference.position.x() += amplitude * std::sin(omega * t);
    vamm::Twist<double> reference_twist = vamm::Twist<double>::Zero();
    reference_twist(0) = amplitude * omega * std::cos(omega * t);
    const vamm::sim::Measurement& measurement = simulation.measurement();
    if (!vamm::ok(controller.step(measurement.q, measurement.estimated_wrench, reference, reference_twist,
                                  base_reference, Eigen::Vector2d::Zero(), dt)))
      return false;
    simulation.command(wmm.base(), controller.command());
    simulation.step();
  }
  wall = seconds_since(begin);
  const double tracking = (simulation.tool_pose().position - start.position).norm();
  return std::isfinite(tracking) && tracking < 0.1;
}

}  // namespace

int main(int argc, char** argv) {
  double sway_seconds = 0.0;
  int repetitions = 3;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seconds=", 10) == 0) sway_seconds = std::atof(argv[i] + 10);
    if (std::strncmp(argv[i], "--repetitions=", 14) == 0) repetitions = std::max(1, std::atoi(argv[i] + 14));
    if (std::strncmp(argv[i], "--out=", 6) == 0) out = argv[i] + 6;
  }

  // The fastest of a few repetitions: on a shared machine the others' load only ever adds time, so the
  // least is the nearest to what one free core does; its breakdown is that run's own.
  Simulation sim = door_scene();
  vamm::sim::DoorTrialResult result;
  double wall = 1e300, cpu = 1e300;
  vamm::sim::LoopTimes times;
  for (int r = 0; r < repetitions; ++r) {
    const auto begin = Clock::now();
    const double cpu_begin = cpu_seconds();
    result = vamm::sim::run_door_trial(sim, DoorTrialConfig::paper());
    cpu = std::min(cpu, cpu_seconds() - cpu_begin);
    const double run_wall = seconds_since(begin);
    if (run_wall < wall) times = result.log.times;
    wall = std::min(wall, run_wall);
  }
  const double simulated = double(result.log.size()) * sim.control_period();
  if (!result.success()) {
    std::fprintf(stderr, "the door trial failed (final phase %s, door %.3f rad): %s\n",
                 vamm::to_string(result.final_phase), result.max_door_angle(), result.log.message.c_str());
    return 1;
  }
  const double factor = simulated / wall;
  const double rest = wall - times.physics - times.controller - times.reference - times.logging;
  const double per_cycle = 1e6 / double(result.log.size());
  std::printf(
      "door trial (phases A-E, door opened to %.1f deg): %.2f s simulated in %.3f s wall, "
      "real-time factor %.1f (target >= 20); %.3f s of CPU, %.1fx on CPU time\n",
      result.max_door_angle() * 180.0 / double(EIGEN_PI), simulated, wall, factor, cpu, simulated / cpu);
  std::printf(
      "  wall time per cycle: %.1f us = physics + measurement %.1f us, controller %.1f us, "
      "sequencer %.1f us, logging %.1f us, setup + loop + clocks %.1f us\n",
      wall * per_cycle, times.physics * per_cycle, times.controller * per_cycle, times.reference * per_cycle,
      times.logging * per_cycle, rest * per_cycle);

  double sway_wall = 0.0;
  if (sway_seconds > 0.0) {
    if (!sway(sway_seconds, sway_wall)) return std::fprintf(stderr, "the sway loop lost its reference\n"), 1;
    std::printf("sway loop (no sequencer): %.1f s simulated in %.3f s wall, real-time factor %.1f\n",
                sway_seconds, sway_wall, sway_seconds / sway_wall);
  }
  if (!out.empty()) {
    std::ofstream file(out);
    file << "{\n  \"trial\": \"door, scenario 1, variable admittance, phases A-E\",\n"
         << "  \"simulated_s\": " << simulated << ",\n  \"wall_s\": " << wall
         << ",\n  \"real_time_factor\": " << factor << ",\n  \"cpu_s\": " << cpu
         << ",\n  \"cpu_time_factor\": " << simulated / cpu << ",\n  \"cycles\": " << result.log.size()
         << ",\n  \"door_angle_rad\": " << result.max_door_angle() << ",\n  \"breakdown_us_per_cycle\": {"
         << "\"physics_and_measurement\": " << times.physics * per_cycle
         << ", \"controller\": " << times.controller * per_cycle
         << ", \"sequencer\": " << times.reference * per_cycle
         << ", \"logging\": " << times.logging * per_cycle
         << ", \"setup_loop_clocks\": " << rest * per_cycle << "}";
    if (sway_seconds > 0.0)
      file << ",\n  \"sway\": {\"simulated_s\": " << sway_seconds << ", \"wall_s\": " << sway_wall
           << ", \"real_time_factor\": " << sway_seconds / sway_wall << "}";
    file << "\n}\n";
  }
  return 0;
}
