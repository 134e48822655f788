#include "vamm/sim/sensitivity_calibration.hpp"

#include <cmath>
#include <string>

namespace vamm::sim {

namespace {

constexpr double kGravity = 9.81;
constexpr double kQuarterTurn = 1.5707963267948966;

using Reading = TorqueSensitivityCalibration<double, kArmJoints>::RestReading;

void require_positive(double value, const char* field) {
  if (!detail::finite_positive(value))
    throw SimulationError(std::string("sensitivity calibration: ") + field + " = " + std::to_string(value) +
                          " must be finite and > 0");
}

int cycles(double seconds, double period) { return static_cast<int>(std::lround(seconds / period)); }

// The wrench the mass's weight exerts on the robot at the tool point, world axes.
Vector6 weight_wrench(const Simulation& sim, const SensitivityCalibrationPlan& plan) {
  const Vector3 force(0.0, 0.0, -plan.mass * kGravity);
  Vector6 wrench;
  wrench << force, (sim.tool_pose().orientation.toRotationMatrix() * plan.offset).cross(force);
  return wrench;
}

SimulationError pose_error(std::size_t index, const std::string& what) {
  return SimulationError("sensitivity calibration: poses[" + std::to_string(index) + "] " + what);
}

// Holds poses[index] for `seconds`; with `reading`, the mean of the sensors' readings and the model's
// torques. A reading taken while the tool touches the scene would book the contact as the sensors' error.
void hold(Simulation& sim, const SensitivityCalibrationPlan& plan, std::size_t index, double seconds,
          Reading* reading = nullptr) {
  const ArmVector& pose = plan.poses[index];
  const int n = cycles(seconds, sim.control_period());
  Reading sum;
  for (int i = 0; i < n; ++i) {
    sim.set_arm_velocities(plan.hold_gain * (pose - sim.arm_positions()));
    sim.step();
    if (reading != nullptr && !sim.measurement().contact_wrench.isZero())
      throw pose_error(index, "puts the tool in contact with the scene");
    sum.measured += sim.measurement().tau_sensor;
    sum.model += sim.measurement().tau_model;
  }
  if (reading == nullptr) return;
  reading->measured = sum.measured / double(n);
  reading->model = sum.model / double(n);
  if (!reading->measured.allFinite() || !reading->model.allFinite())
    throw pose_error(index, "gives a reading at rest that is not finite");
}

// One pose: read at rest, hang the mass, read again, take the mass off.
void add_pose(Simulation& sim, const SensitivityCalibrationPlan& plan, std::size_t index,
              const Coordinates& start, TorqueSensitivityCalibration<double, kArmJoints>& calibration) {
  Coordinates q = start;
  q.tail<kArmJoints>() = plan.poses[index];
  sim.reset(q);
  Reading unloaded, loaded;
  hold(sim, plan, index, plan.settle_time);
  hold(sim, plan, index, plan.average_time, &unloaded);
  const Vector6 weight = weight_wrench(sim, plan);
  sim.apply_tool_wrench(weight);
  hold(sim, plan, index, plan.settle_time);
  hold(sim, plan, index, plan.average_time, &loaded);
  sim.apply_tool_wrench(Vector6::Zero());
  if (calibration.add_pose(unloaded, loaded, sim.arm_jacobian(), weight) != Status::Ok)
    throw pose_error(index, "gives a tool Jacobian that is not finite");
}

}  // namespace

SensitivityCalibrationPlan SensitivityCalibrationPlan::gen3() {
  SensitivityCalibrationPlan plan;
  ArmVector q0 = Simulation::paper_q0().tail<kArmJoints>();
  q0(6) = kQuarterTurn;  // the bar horizontal, so that the weight turns joint 7
  plan.poses = {
      q0,
      (ArmVector() << 0.0, 0.3, kQuarterTurn, 1.2, kQuarterTurn, 0.6, 0.0).finished(),
      (ArmVector() << 0.0, 0.6, -kQuarterTurn, 1.0, -kQuarterTurn, 0.8, kQuarterTurn).finished(),
      (ArmVector() << 0.0, -0.3, 0.0, 2.0, 0.0, -0.8, -kQuarterTurn).finished(),
      (ArmVector() << 0.0, 0.4, 0.8, 1.6, -0.8, 1.2, 0.8).finished(),
  };
  return plan;
}

void SensitivityCalibrationPlan::validate() const {
  if (poses.empty()) throw SimulationError("sensitivity calibration: poses is empty");
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (!poses[i].allFinite()) throw pose_error(i, "is not finite");
  require_positive(mass, "mass");
  if (!offset.allFinite()) throw SimulationError("sensitivity calibration: offset is not finite");
  require_positive(settle_time, "settle_time");
  require_positive(average_time, "average_time");
  require_positive(hold_gain, "hold_gain");
  if (const Validation v = fit.validate(); !v.valid()) throw SimulationError(v);
}

SensitivityCalibrationResult calibrate_torque_sensitivity(Simulation& sim,
                                                          const SensitivityCalibrationPlan& plan) {
  plan.validate();
  const Coordinates start = sim.q();
  TorqueSensitivityCalibration<double, kArmJoints> calibration(plan.fit);
  sim.set_base_rates(Vector3::Zero());
  try {
    for (std::size_t i = 0; i < plan.poses.size(); ++i) add_pose(sim, plan, i, start, calibration);
  } catch (...) {
    sim.reset(start);  // a failed calibration leaves the simulation where it was, the mass off
    throw;
  }
  sim.reset(start);

  SensitivityCalibrationResult result;
  if (const Validation v = calibration.fit(result.sensitivity); !v.valid()) throw SimulationError(v);
  result.load_torque = calibration.load_torque();
  for (int joint = 0; joint < kArmJoints; ++joint) result.identified.push_back(calibration.identified(joint));
  sim.set_torque_sensitivity(result.sensitivity);
  return result;
}

}  // namespace vamm::sim
