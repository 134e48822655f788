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

// Holds `pose` for `seconds`; with `reading`, the mean of the sensors' readings and the model's torques.
void hold(Simulation& sim, const ArmVector& pose, double gain, double seconds, Reading* reading = nullptr) {
  const int n = cycles(seconds, sim.control_period());
  Reading sum;
  for (int i = 0; i < n; ++i) {
    sim.set_arm_velocities(gain * (pose - sim.arm_positions()));
    sim.step();
    sum.measured += sim.measurement().tau_sensor;
    sum.model += sim.measurement().tau_model;
  }
  if (reading == nullptr) return;
  reading->measured = sum.measured / double(n);
  reading->model = sum.model / double(n);
  if (!reading->measured.allFinite() || !reading->model.allFinite())
    throw SimulationError("sensitivity calibration: a reading at rest is not finite");
}

// The wrench the mass's weight exerts on the robot at the tool point, world axes.
Vector6 weight_wrench(const Simulation& sim, const SensitivityCalibrationPlan& plan) {
  const Vector3 force(0.0, 0.0, -plan.mass * kGravity);
  Vector6 wrench;
  wrench << force, (sim.tool_pose().orientation.toRotationMatrix() * plan.offset).cross(force);
  return wrench;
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
  for (const ArmVector& pose : poses)
    if (!pose.allFinite()) throw SimulationError("sensitivity calibration: a pose is not finite");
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
  for (const ArmVector& pose : plan.poses) {
    Coordinates q = start;
    q.tail<kArmJoints>() = pose;
    sim.reset(q);
    Reading unloaded, loaded;
    hold(sim, pose, plan.hold_gain, plan.settle_time);
    hold(sim, pose, plan.hold_gain, plan.average_time, &unloaded);
    const Vector6 weight = weight_wrench(sim, plan);
    sim.apply_tool_wrench(weight);
    hold(sim, pose, plan.hold_gain, plan.settle_time);
    hold(sim, pose, plan.hold_gain, plan.average_time, &loaded);
    sim.apply_tool_wrench(Vector6::Zero());
    if (calibration.add_pose(unloaded, loaded, sim.arm_jacobian(), weight) != Status::Ok)
      throw SimulationError("sensitivity calibration: the Jacobian at a pose is not finite");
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
