#include "vamm/sim/sensitivity_calibration.hpp"

#include <cmath>
#include <string>

namespace vamm::sim {

namespace {

constexpr double kGravity = 9.81;
constexpr double kQuarterTurn = 1.5707963267948966;
constexpr double kPi = 3.141592653589793;

using Reading = TorqueSensitivityCalibration<double, kArmJoints>::RestReading;

void require_positive(double value, const char* field) {
  if (!detail::finite_positive(value))
    throw SimulationError(std::string("sensitivity calibration: ") + field + " = " + std::to_string(value) +
                          " must be finite and > 0");
}

int cycles(double seconds, double period) { return static_cast<int>(std::lround(seconds / period)); }

// The wrench the mass exerts on the robot at the tool point, world axes, its centre accelerating at
// `acceleration` (zero at rest) with the tool at `tool`: [m (g - a); (R r) x m (g - a)].
Vector6 load_wrench(const Pose<double>& tool, const SensitivityCalibrationPlan& plan,
                    const Vector3& acceleration = Vector3::Zero()) {
  const Vector3 force = plan.mass * (Vector3(0.0, 0.0, -kGravity) - acceleration);
  Vector6 wrench;
  wrench << force, (tool.orientation.toRotationMatrix() * plan.offset).cross(force);
  return wrench;
}

Vector3 load_centre(const Pose<double>& tool, const SensitivityCalibrationPlan& plan) {
  return tool.position + tool.orientation.toRotationMatrix() * plan.offset;
}

bool touches_scene(const Simulation& sim) { return !sim.measurement().contact_wrench.isZero(); }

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
    if (reading != nullptr && touches_scene(sim))
      throw pose_error(index, "puts the tool in contact with the scene");
    sum.measured += sim.measurement().tau_sensor;
    sum.model += sim.measurement().tau_model;
  }
  if (reading == nullptr) return;
  reading->measured = sum.measured / double(n);
  reading->model = sum.model / double(n);
  reading->samples = double(n);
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
  sim.set_tool_load(plan.mass, plan.offset);
  hold(sim, plan, index, plan.settle_time);
  hold(sim, plan, index, plan.average_time, &loaded);
  const Vector6 weight = load_wrench(sim.tool_pose(), plan);
  const ArmJacobian jacobian = sim.arm_jacobian();
  sim.set_tool_load(0.0, Vector3::Zero());
  if (calibration.add_pose(unloaded, loaded, jacobian, weight) != Status::Ok)
    throw pose_error(index, "gives a tool Jacobian that is not finite");
}

// What the robot records at one instant of the swing: its readings, the tool Jacobian and pose.
struct SwingSample {
  Reading reading;
  ArmJacobian jacobian;
  Pose<double> tool;
};

// One run of the swing from rest, with or without the mass; one sample per control cycle, each of the
// instant its measurement describes, plus the tool's pose one cycle past the last.
std::vector<SwingSample> swing(Simulation& sim, const SensitivityCalibrationPlan& plan,
                               const Coordinates& start, bool loaded) {
  const double omega = 2.0 * kPi / plan.swing_period;
  const double dt = sim.control_period();
  const int n = plan.swing_cycles * cycles(plan.swing_period, dt);
  Coordinates q = start;
  q.tail<kArmJoints>() = plan.swing_pose;
  q(kBaseCoordinates) -= plan.swing_amplitude;
  sim.reset(q);
  if (loaded) sim.set_tool_load(plan.mass, plan.offset);
  std::vector<SwingSample> samples(static_cast<std::size_t>(n) + 1);
  for (int i = 0; i < n; ++i) {
    SwingSample& sample = samples[static_cast<std::size_t>(i)];
    sample.tool = sim.tool_pose();
    const double t = i * dt;
    ArmVector reference = plan.swing_pose, rate = ArmVector::Zero();
    reference(0) -= plan.swing_amplitude * std::cos(omega * t);
    rate(0) = plan.swing_amplitude * omega * std::sin(omega * t);
    sim.set_arm_velocities(rate + plan.hold_gain * (reference - sim.arm_positions()));
    sim.step();
    if (touches_scene(sim))
      throw SimulationError("sensitivity calibration: the swing puts the tool in contact with the scene");
    sample.reading.measured = sim.measurement().tau_sensor;
    sample.reading.model = sim.measurement().tau_model;
    sample.jacobian = sim.measurement().jacobian;
  }
  samples.back().tool = sim.tool_pose();
  return samples;
}

// The swing without and then with the mass, paired instant by instant. The mass's acceleration is its
// centre's second difference: under the semi-implicit integrator, exactly the acceleration of the
// instant between the three positions.
void add_swing(Simulation& sim, const SensitivityCalibrationPlan& plan, const Coordinates& start,
               TorqueSensitivityCalibration<double, kArmJoints>& calibration) {
  const std::vector<SwingSample> unloaded = swing(sim, plan, start, false);
  const std::vector<SwingSample> loaded = swing(sim, plan, start, true);
  sim.set_tool_load(0.0, Vector3::Zero());
  const double dt2 = sim.control_period() * sim.control_period();
  std::vector<Vector3> centre;
  centre.reserve(loaded.size());
  for (const SwingSample& sample : loaded) centre.push_back(load_centre(sample.tool, plan));
  for (std::size_t i = 1; i + 1 < loaded.size(); ++i) {
    const Vector3 acceleration = (centre[i + 1] - 2.0 * centre[i] + centre[i - 1]) / dt2;
    const Vector6 wrench = load_wrench(loaded[i].tool, plan, acceleration);
    const Status added =
        calibration.add_pose(unloaded[i].reading, loaded[i].reading, loaded[i].jacobian, wrench);
    if (added != Status::Ok)
      throw SimulationError("sensitivity calibration: the swing gives a reading that is not finite");
  }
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
  // Reaching forward, the tool pointing down, the bar turned outward: the mass 0.75 m from joint 1's
  // axis and 0.19 m above the arm's base, clear of the deck and of ground obstacles.
  plan.swing_pose << 0.0, 0.9, 0.0, 0.9, 0.0, 1.3, 2.0 * kQuarterTurn;
  plan.swing_cycles = 3;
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
  if (swing_cycles < 0)
    throw SimulationError("sensitivity calibration: swing_cycles = " + std::to_string(swing_cycles) +
                          " must be >= 0");
  if (swing_cycles > 0) {
    if (!swing_pose.allFinite()) throw SimulationError("sensitivity calibration: swing_pose is not finite");
    require_positive(swing_amplitude, "swing_amplitude");
    require_positive(swing_period, "swing_period");
  }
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
    if (plan.swing_cycles > 0) add_swing(sim, plan, start, calibration);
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
