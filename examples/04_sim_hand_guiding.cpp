// Hand guiding in MuJoCo (Sec. 4.3 in simulation): the WMM holds the paper's initial pose while a
// simulated operator pushes the tool about 20 mm along +x and lets go. The controller sees only the wrench
// estimated from the Gen3's joint torques (model errors, sensor noise, bias, delay at their defaults).
// Three trials per gain law, the operator varying from trial to trial; prints the peak and RMS operator
// force per law (the paper's Table 4 reports 35.3 / 15.4 / 11.9 N peak on the real robot) and the real-time
// factor. Exits non-zero if a trial fails or the variable law does not need less force than the fixed one.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <random>

#include "vamm/controller.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/sim/runner.hpp"

namespace {

using vamm::sim::Simulation;
using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;

constexpr int kTrials = 3;
constexpr double kDuration = 8.0;

Wmm model_of(const Simulation& sim) {
  const vamm::sim::WmmGeometry& g = sim.geometry();
  return Wmm(sim.mecanum_base(), vamm::gen3_chain<double>(g.tool_length),
             vamm::mount_from_xyz_yaw(g.mount_position.x(), g.mount_position.y(), g.mount_position.z(),
                                      g.mount_yaw));
}

struct Summary {
  double peak = 0.0;
  double rms = 0.0;
  double estimate_error = 0.0;  // RMS of |estimated - true| force while the hand pushes
  bool ok = true;
};

template <typename Law>
Summary run_law(std::uint64_t first_seed) {
  Summary summary;
  for (int trial = 0; trial < kTrials; ++trial) {
    vamm::sim::SimulationOptions options;
    options.seed = first_seed + static_cast<std::uint64_t>(trial);
    Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options);
    std::mt19937_64 random(options.seed);
    sim.attach_operator(vamm::sim::Operator(
        vamm::sim::sample_operator(vamm::sim::OperatorParameters(), vamm::sim::OperatorVariation(), random)));

    Wmm wmm = model_of(sim);
    if (!vamm::ok(wmm.update(sim.q()))) return Summary{0, 0, 0, false};
    using Controller = vamm::Controller<Wmm, Law, 2>;
    Controller controller(wmm, typename Controller::Config{});
    controller.reset(sim.tool_pose());
    vamm::sim::TrialReference hold;
    hold.ee = sim.tool_pose();
    hold.base = sim.q().head<2>();
    vamm::sim::RunnerOptions run;
    run.duration = kDuration;
    const vamm::sim::TrialLog log = vamm::sim::run_trial(
        sim, controller, [&](double, const Simulation&) { return hold; }, run);
    if (log.status != vamm::Status::Ok || log.diverged) {
      std::fprintf(stderr, "trial failed: %s\n", log.message.c_str());
      summary.ok = false;
      continue;
    }
    double peak = 0.0, sum = 0.0, error_sum = 0.0;
    int pushing = 0;
    for (std::size_t i = 0; i < log.size(); ++i) {
      const double force = log.true_wrench[i].head<3>().norm();
      peak = std::max(peak, force);
      sum += force * force;
      if (force > 1.0) {
        error_sum += (log.estimated_wrench[i] - log.true_wrench[i]).head<3>().squaredNorm();
        ++pushing;
      }
    }
    summary.peak += peak / kTrials;
    summary.rms += std::sqrt(sum / double(log.size())) / kTrials;
    summary.estimate_error += std::sqrt(error_sum / std::max(pushing, 1)) / kTrials;
  }
  return summary;
}

}  // namespace

int main() {
  const std::clock_t cpu_start = std::clock();
  const auto wall_start = std::chrono::steady_clock::now();
  const Summary fixed = run_law<vamm::FixedGains<double>>(1);
  const Summary tank = run_law<vamm::EnergyTankGains<double>>(1);
  const Summary variable = run_law<vamm::VariableGains<double>>(1);
  const double cpu = double(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  std::printf("hand guiding in MuJoCo, %d trials per law, wrench estimated from joint torques\n", kTrials);
  std::printf("%-10s %14s %13s %26s\n", "law", "peak force/N", "RMS force/N", "estimate error (RMS)/N");
  const char* names[] = {"fixed", "tank", "variable"};
  const Summary* results[] = {&fixed, &tank, &variable};
  for (int i = 0; i < 3; ++i)
    std::printf("%-10s %14.2f %13.2f %26.2f\n", names[i], results[i]->peak, results[i]->rms,
                results[i]->estimate_error);
  const double simulated = 3.0 * kTrials * kDuration;
  std::printf("%.0f s simulated: real-time factor %.1f per CPU second (%.1f by the wall clock)\n", simulated,
              simulated / cpu, simulated / wall);

  if (!fixed.ok || !tank.ok || !variable.ok) return 1;
  if (!(variable.peak < fixed.peak)) {
    std::fprintf(stderr, "the variable law needed more force than the fixed one\n");
    return 1;
  }
  return 0;
}
