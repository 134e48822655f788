// Simulation speed with the controller in the loop: the door scene (MuJoCo 2.2, the mecanum WMM, the
// latched door), each 1 ms cycle reading the simulated joint-torque wrench estimate, running the full
// controller (variable admittance, eq. 9, eq. 6) and commanding the servos. The EE reference sways
// +-3 cm along the world x axis at 0.5 Hz and the base holds its place. The real-time factor is
// simulated time over wall-clock time; --out writes it as JSON for performance_table.py. Exits
// non-zero if a controller step fails or the simulation diverges.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include "vamm/controller.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/sim/simulation.hpp"

namespace {

using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;
using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>, 2>;

Wmm model_of(const vamm::sim::Simulation& simulation) {
  const vamm::sim::WmmGeometry& g = simulation.geometry();
  return Wmm(simulation.mecanum_base(), vamm::gen3_chain<double>(g.tool_length),
             vamm::mount_from_xyz_yaw(g.mount_position.x(), g.mount_position.y(), g.mount_position.z(),
                                      g.mount_yaw));
}

}  // namespace

int main(int argc, char** argv) {
  double simulated_seconds = 5.0;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--seconds=", 10) == 0) simulated_seconds = std::atof(argv[i] + 10);
    if (std::strncmp(argv[i], "--out=", 6) == 0) out = argv[i] + 6;
  }

  vamm::sim::Simulation simulation;
  simulation.reset(vamm::sim::Simulation::paper_q0());
  Wmm wmm = model_of(simulation);
  const vamm::sim::Coordinates q0 = simulation.measurement().q;
  if (!vamm::ok(wmm.update(q0))) return std::fprintf(stderr, "model update failed\n"), 1;
  Controller controller(wmm, Controller::Config{});
  const vamm::Pose<double> start{wmm.ee_pose().translation(), Eigen::Quaterniond(wmm.ee_pose().linear())};
  controller.reset(start);
  const Eigen::Vector2d base_reference = q0.head<2>();
  const double dt = simulation.control_period();
  const double omega = 2.0 * double(EIGEN_PI) * 0.5;
  const double amplitude = 0.03;
  const int cycles = static_cast<int>(std::lround(simulated_seconds / dt));

  const auto begin = std::chrono::steady_clock::now();
  for (int k = 0; k < cycles; ++k) {
    const double t = k * dt;
    vamm::Pose<double> reference = start;
    reference.position.x() += amplitude * std::sin(omega * t);
    vamm::Twist<double> reference_twist = vamm::Twist<double>::Zero();
    reference_twist(0) = amplitude * omega * std::cos(omega * t);
    const vamm::sim::Measurement& measurement = simulation.measurement();
    const vamm::Status status = controller.step(measurement.q, measurement.estimated_wrench, reference,
                                                reference_twist, base_reference, Eigen::Vector2d::Zero(), dt);
    if (!vamm::ok(status)) {
      std::fprintf(stderr, "controller step %d: %s\n", k, vamm::to_string(status));
      return 1;
    }
    simulation.command(wmm.base(), controller.command());
    simulation.step();
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();

  const vamm::Pose<double> tool = simulation.tool_pose();
  const double tracking = (tool.position - start.position).norm();
  if (!std::isfinite(tracking) || tracking > 0.1) {
    std::fprintf(stderr, "the closed loop lost the reference: tool %.3f m from its start\n", tracking);
    return 1;
  }
  const double factor = simulated_seconds / wall;
  std::printf("closed loop in the door scene: %.1f s simulated in %.3f s wall, real-time factor %.1f\n",
              simulated_seconds, wall, factor);
  if (!out.empty()) {
    std::ofstream file(out);
    file << "{\n  \"simulated_s\": " << simulated_seconds << ",\n  \"wall_s\": " << wall
         << ",\n  \"real_time_factor\": " << factor << ",\n  \"cycles\": " << cycles << "\n}\n";
  }
  return 0;
}
