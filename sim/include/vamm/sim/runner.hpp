#pragma once
// The closed-loop runner: one trial of a controller (any gain law, any base model) in a Simulation,
// following reference trajectories, logged at every control cycle. Each cycle: the latest measurement
// (the joint-torque wrench estimate, or the ground truth if asked) -> controller.step -> wheel speeds
// and arm joint velocities through the base model's G -> one control period of physics.
// No Python in the loop; the Python binding hands the log over as numpy arrays.
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "vamm/pose.hpp"
#include "vamm/sim/simulation.hpp"
#include "vamm/status.hpp"

namespace vamm::sim {

// The references at one instant: the EE pose and twist (eq. 9's x_e^r) and the base task x_b^d, its
// rate, on the controller's base rows (at most three: x, y, theta).
struct TrialReference {
  Pose<double> ee;
  Vector6 ee_twist = Vector6::Zero();
  Eigen::VectorXd base = Eigen::VectorXd::Zero(2);
  Eigen::VectorXd base_rate = Eigen::VectorXd::Zero(2);
};

struct RunnerOptions {
  double duration = 10.0;
  // Feed the controller the exact wrench instead of the joint-torque estimate (an ideal wrist sensor).
  bool use_true_wrench = false;
  // Engage the grasp by itself whenever the tool comes within tolerance of the lever.
  bool auto_grasp = false;
};

// Wall-clock time in each part of the loop, summed over the trial's cycles (steady_clock): the
// references (for the door trial the sequencer, perception and tares), controller.step, the physics with
// the measurement (MuJoCo, the robot model's torques, the wrench estimate) and the log row. Two clock
// reads per part and cycle, some 0.1 us against a cycle's tens of microseconds.
struct LoopTimes {
  double reference = 0.0;
  double controller = 0.0;
  double physics = 0.0;
  double logging = 0.0;
};

// One row per control cycle. Poses are [x, y, z, w, qx, qy, qz]; wrenches [f; tau] on the robot at
// the tool point, world axes; gains are the diagonals [translational; rotational]; alpha and the tank
// energy are NaN for gain laws that have none.
struct TrialLog {
  std::vector<double> time;
  std::vector<Coordinates> q;
  std::vector<Eigen::VectorXd> command;
  std::vector<Eigen::Matrix<double, 7, 1>> tool_pose;
  std::vector<Eigen::Matrix<double, 7, 1>> reference_pose;
  std::vector<Eigen::Matrix<double, 7, 1>> compliant_pose;
  std::vector<Vector6> ee_error;  // the controller's [p_c - p; e_O(q_c, q)]
  std::vector<Eigen::VectorXd> base_reference;
  std::vector<Eigen::VectorXd> base_error;
  std::vector<Vector6> estimated_wrench;
  std::vector<Vector6> true_wrench;
  std::vector<Vector6> sensor_wrench;
  std::vector<Eigen::Vector2d> alpha;
  std::vector<Vector6> stiffness;
  std::vector<Vector6> damping;
  std::vector<Vector6> mass;
  std::vector<double> tank_energy;
  std::vector<double> door_angle;
  std::vector<double> lever_angle;
  std::vector<double> clearance;  // base to nearest obstacle footprint (m)
  std::vector<int> grasped;
  std::vector<int> latched;
  LoopTimes times;
  // How the trial ended: Ok, or the controller's status at the cycle it failed, or diverged.
  Status status = Status::Ok;
  bool diverged = false;
  std::string message;

  std::size_t size() const noexcept { return time.size(); }
};

namespace detail {

using LoopClock = std::chrono::steady_clock;

inline double seconds_between(LoopClock::time_point begin, LoopClock::time_point end) {
  return std::chrono::duration<double>(end - begin).count();
}

// The references of this cycle, their time added to log.times.reference.
template <typename ReferenceFn_>
TrialReference timed_reference(ReferenceFn_& reference, double t, Simulation& sim, TrialLog& log) {
  const LoopClock::time_point begin = LoopClock::now();
  TrialReference target = reference(t, sim);
  log.times.reference += seconds_between(begin, LoopClock::now());
  return target;
}

template <typename Law_, typename = void>
struct HasAlpha : std::false_type {};
template <typename Law_>
struct HasAlpha<Law_, std::void_t<decltype(std::declval<const Law_&>().alpha())>> : std::true_type {};

template <typename Law_, typename = void>
struct HasTank : std::false_type {};
template <typename Law_>
struct HasTank<Law_, std::void_t<decltype(std::declval<const Law_&>().tank_energy())>> : std::true_type {};

template <typename Law_>
Eigen::Vector2d alpha_of(const Law_& law) {
  if constexpr (HasAlpha<Law_>::value)
    return law.alpha().template cast<double>();
  else
    return Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN());
}

template <typename Law_>
double tank_energy_of(const Law_& law) {
  if constexpr (HasTank<Law_>::value)
    return double(law.tank_energy());
  else
    return std::numeric_limits<double>::quiet_NaN();
}

inline Eigen::Matrix<double, 7, 1> pose_row(const Pose<double>& pose) {
  Eigen::Matrix<double, 7, 1> row;
  row << pose.position, pose.orientation.w(), pose.orientation.x(), pose.orientation.y(),
      pose.orientation.z();
  return row;
}

template <typename Gains_>
Vector6 diagonal(const Gains_& translational, const Gains_& rotational) {
  Vector6 both;
  both << translational.template cast<double>(), rotational.template cast<double>();
  return both;
}

template <typename Controller_>
void log_cycle(TrialLog& log, const Simulation& sim, const Controller_& controller,
               const TrialReference& reference, double t) {
  const auto& report = controller.report();
  const Measurement& m = sim.measurement();
  log.time.push_back(t);
  log.q.push_back(m.q);
  log.command.push_back(controller.command().template cast<double>());
  log.tool_pose.push_back(pose_row(sim.tool_pose()));
  log.reference_pose.push_back(pose_row(reference.ee));
  log.compliant_pose.push_back(pose_row(report.compliant_pose));
  log.ee_error.push_back(report.ee_error.template cast<double>());
  log.base_reference.push_back(reference.base);
  log.base_error.push_back(report.base_error.template cast<double>());
  log.estimated_wrench.push_back(m.estimated_wrench);
  log.true_wrench.push_back(m.true_wrench);
  log.sensor_wrench.push_back(m.sensor_wrench);
  const auto& gains = report.admittance_gains;
  log.stiffness.push_back(diagonal(gains.translational.stiffness, gains.rotational.stiffness));
  log.damping.push_back(diagonal(gains.translational.damping, gains.rotational.damping));
  log.mass.push_back(diagonal(gains.translational.mass, gains.rotational.mass));
  log.alpha.push_back(alpha_of(controller.admittance().gain_law()));
  log.tank_energy.push_back(tank_energy_of(controller.admittance().gain_law()));
  log.door_angle.push_back(sim.door_angle());
  log.lever_angle.push_back(sim.lever_angle());
  log.clearance.push_back(sim.base_obstacle_clearance());
  log.grasped.push_back(sim.grasped() ? 1 : 0);
  log.latched.push_back(sim.latched() ? 1 : 0);
}

// One closed-loop cycle once the references are known: controller.step on the encoders q and the
// measured wrench -> wheel and joint speeds through the base model's G -> one control period of physics
// -> the log row. Returns false, with the log's status or divergence filled in, when the trial must stop.
template <typename Controller_>
bool close_loop_cycle(Simulation& sim, Controller_& controller, const Coordinates& q, const Vector6& wrench,
                      const TrialReference& target, double t, TrialLog& log) {
  using Scalar = typename Controller_::Scalar;
  const LoopClock::time_point begin = LoopClock::now();
  const Status status = controller.step(
      q.template cast<Scalar>(), Wrench<Scalar>(wrench.template cast<Scalar>()),
      Pose<Scalar>{target.ee.position.template cast<Scalar>(), target.ee.orientation.template cast<Scalar>()},
      Twist<Scalar>(target.ee_twist.template cast<Scalar>()), target.base.template cast<Scalar>(),
      target.base_rate.template cast<Scalar>(), Scalar(sim.control_period()));
  const LoopClock::time_point stepped = LoopClock::now();
  log.times.controller += seconds_between(begin, stepped);
  if (!ok(status)) {
    log.status = status;
    log.message = std::string("controller step at t = ") + std::to_string(t) + " s: " + to_string(status);
    return false;
  }
  sim.command(controller.model().base(), controller.command().template cast<double>());
  try {
    sim.step();
  } catch (const DivergenceError& e) {
    log.diverged = true;
    log.message = e.what();
    return false;
  }
  const LoopClock::time_point simulated = LoopClock::now();
  log.times.physics += seconds_between(stepped, simulated);
  log_cycle(log, sim, controller, target, t);
  log.times.logging += seconds_between(simulated, LoopClock::now());
  return true;
}

}  // namespace detail

// Runs one trial from the simulation's present state. reference(t, sim) -> TrialReference is called
// once per cycle (it may also act on the scene, e.g. release the grasp at the end of a phase). The
// controller's model must be the scene's robot (base model, Gen3 chain, mount): see wmm.xml.
template <typename Controller_, typename ReferenceFn_>
TrialLog run_trial(Simulation& sim, Controller_& controller, ReferenceFn_&& reference,
                   const RunnerOptions& options) {
  TrialLog log;
  sim.set_auto_grasp(options.auto_grasp);
  const double dt = sim.control_period();
  const long cycles = std::lround(options.duration / dt);
  for (long k = 0; k < cycles; ++k) {
    const double t = sim.time();
    const TrialReference target = detail::timed_reference(reference, t, sim, log);
    // The encoders are read now; the wrench is the latest measured one, a cycle old (see Simulation).
    const Measurement& m = sim.measurement();
    const Vector6& wrench = options.use_true_wrench ? m.true_wrench : m.estimated_wrench;
    if (!detail::close_loop_cycle(sim, controller, sim.q(), wrench, target, t, log)) break;
  }
  return log;
}

}  // namespace vamm::sim
