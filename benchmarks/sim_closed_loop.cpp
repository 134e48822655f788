// Simulation speed of a real door trial (Sec. 4.3) with everything in the loop, on one core: the door
// scene (MuJoCo 2.2, the mecanum WMM, the latched door, the box of scenario 1), each 1 ms cycle the
// door sequencer's references (phases A-E, the base path around the mapped box, the EE carried to the
// observed handle), the simulated joint-torque wrench estimate, the full controller (variable
// admittance, eq. 9, eq. 6, base rows x, y, theta) and the servos, from the start until the door is
// open (sim/include/vamm/sim/door_trial.hpp, the experiment's defaults). The real-time factor is the
// trial's simulated length over its wall-clock time.
//
// Then a breakdown of its CPU time, by replaying the trial's own log piece by piece on a fresh scene:
// the physics and measurement alone (Simulation::step with the logged commands, which includes the
// robot's model torques and the wrench estimator) and the controller alone (its steps on the logged
// encoders, wrenches and references). The rest is the sequencer, the logging and the loop.
// Each is the best of --repetitions=N runs (3). --seconds=S also times the older swaying-reference loop for S
// simulated seconds (the EE reference sways +-3 cm along x at 0.5 Hz, the base holds), reported beside. --out
// writes JSON for performance_table.py. Exits non-zero if the door trial fails or the sway loop loses its
// reference.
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

// Physics and measurement alone: the trial's commands replayed open loop on a fresh scene.
double time_physics(const vamm::sim::TrialLog& log) {
  Simulation sim = door_scene();
  sim.reset(Simulation::paper_q0());
  sim.set_auto_grasp(true);
  const vamm::MecanumBase<double> base = sim.mecanum_base();
  const double begin = cpu_seconds();
  for (const Eigen::VectorXd& v : log.command) {
    sim.command(base, Eigen::Matrix<double, 11, 1>(v));
    sim.step();
  }
  return cpu_seconds() - begin;
}

// The controller alone: its steps on the logged encoders, wrenches and references (3 base rows).
double time_controller(const vamm::sim::TrialLog& log, const Simulation& scene) {
  Wmm wmm = vamm::sim::door_trial_model(scene, DoorTrialConfig().wheel_rim_speed_limit);
  using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>, 3>;
  Controller controller(wmm, Controller::Config{});
  const auto& r0 = log.reference_pose.front();
  controller.reset(vamm::Pose<double>{r0.head<3>(), Eigen::Quaterniond(r0(3), r0(4), r0(5), r0(6))});
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const double begin = cpu_seconds();
  for (std::size_t k = 0; k < log.size(); ++k) {
    const auto& r = log.reference_pose[k];
    const vamm::Pose<double> reference{r.head<3>(), Eigen::Quaterniond(r(3), r(4), r(5), r(6))};
    const vamm::Status status =
        controller.step(log.q[k], vamm::Wrench<double>(log.estimated_wrench[k]), reference,
                        vamm::Twist<double>::Zero(), Eigen::Vector3d(log.base_reference[k]), zero, 0.001);
    if (!vamm::ok(status))
      std::fprintf(stderr, "replayed controller step %zu: %s\n", k, vamm::to_string(status));
  }
  return cpu_seconds() - begin;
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

  // The best of a few repetitions of each measurement: on a shared machine the others' load only ever
  // adds time, so the least is the nearest to what one free core does.
  Simulation sim = door_scene();
  vamm::sim::DoorTrialResult result;
  double wall = 1e300, cpu = 1e300, physics = 1e300, control = 1e300;
  for (int r = 0; r < repetitions; ++r) {
    const auto begin = Clock::now();
    const double cpu_begin = cpu_seconds();
    result = vamm::sim::run_door_trial(sim, DoorTrialConfig::paper());
    cpu = std::min(cpu, cpu_seconds() - cpu_begin);
    wall = std::min(wall, seconds_since(begin));
  }
  const double simulated = double(result.log.size()) * sim.control_period();
  if (!result.success()) {
    std::fprintf(stderr, "the door trial failed (final phase %s, door %.3f rad): %s\n",
                 vamm::to_string(result.final_phase), result.max_door_angle(), result.log.message.c_str());
    return 1;
  }
  const double factor = simulated / wall;
  for (int r = 0; r < repetitions; ++r) {
    physics = std::min(physics, time_physics(result.log));
    control = std::min(control, time_controller(result.log, sim));
  }
  const double rest = cpu - physics - control;
  const double per_cycle = 1e6 / double(result.log.size());
  std::printf(
      "door trial (phases A-E, door opened to %.1f deg): %.2f s simulated in %.3f s wall, "
      "real-time factor %.1f (target >= 20); %.3f s of CPU, %.1fx on CPU time\n",
      result.max_door_angle() * 180.0 / double(EIGEN_PI), simulated, wall, factor, cpu, simulated / cpu);
  std::printf(
      "  CPU time per cycle: %.1f us = physics + measurement %.1f us, controller %.1f us, "
      "sequencer + logging + loop %.1f us (the difference of separately timed parts: near 0, the "
      "parts' own timing noise, which the replayed physics' colder caches can make negative)\n",
      cpu * per_cycle, physics * per_cycle, control * per_cycle, rest * per_cycle);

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
         << "\"physics_and_measurement\": " << physics * per_cycle
         << ", \"controller\": " << control * per_cycle
         << ", \"sequencer_logging_loop\": " << rest * per_cycle << "}";
    if (sway_seconds > 0.0)
      file << ",\n  \"sway\": {\"simulated_s\": " << sway_seconds << ", \"wall_s\": " << sway_wall
           << ", \"real_time_factor\": " << sway_seconds / sway_wall << "}";
    file << "\n}\n";
  }
  return 0;
}
