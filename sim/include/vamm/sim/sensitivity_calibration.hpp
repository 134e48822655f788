#pragma once
// The joint torque sensors' sensitivity calibration as a robot runs it (vamm/torque_sensitivity.hpp):
// a calibration mass hung at the tool, a few poses held at rest, each read without and with the mass.
// In the simulator the mass is its weight applied at the tool point (Simulation::apply_tool_wrench),
// [m g; (R r) x m g] for a mass centred r from the tool point in the tool frame.
#include <vector>

#include "vamm/sim/simulation.hpp"
#include "vamm/torque_sensitivity.hpp"

namespace vamm::sim {

struct SensitivityCalibrationPlan {
  // Arm joint angles held at rest, the base where it stands. The defaults (gen3()) load joints 2-7 each
  // with at least 3 N m of the mass's torque over the set; no weight loads joint 1 (its axis is
  // vertical), which keeps sensitivity 1.
  std::vector<ArmVector> poses;
  // 2 kg, half the Gen3's rated payload, on a 0.1 m bar along the tool's x axis, so that its weight also
  // turns the wrist's last joint.
  double mass = 2.0;
  Vector3 offset = Vector3(0.1, 0.0, 0.0);
  // At each pose: settle, read (averaged), hang the mass, settle, read. 0.5 s lets the servos' transient
  // die out; 0.3 s of readings averages the sensors' noise to 0.006 N m (0.1 N m per 1 kHz sample).
  double settle_time = 0.5;
  double average_time = 0.3;
  // The hold is a joint position loop at the velocity level, v = hold_gain (q_pose - q), on the Gen3's
  // velocity servos: the mass sags the arm a few milliradians, which the fit takes from the model.
  double hold_gain = 20.0;
  TorqueSensitivityConfig<double> fit;

  static SensitivityCalibrationPlan gen3();
  // Throws SimulationError naming the first bad field.
  void validate() const;
};

struct SensitivityCalibrationResult {
  ArmVector sensitivity = ArmVector::Ones();   // k per joint, 1 where not identified
  ArmVector load_torque = ArmVector::Zero();   // root sum of squares of the mass's torques per joint
  std::vector<bool> identified;                // per joint
};

// Runs the plan from the simulation's present base pose, sets the fitted sensitivity on its estimator
// (Simulation::set_torque_sensitivity) and returns it. It ends with the mass off and the simulation
// reset to the coordinates it started from (reset() keeps the sensitivity; tare after it), whether it
// succeeds or not. Throws SimulationError, naming the field or the pose, if the plan is invalid, a pose
// puts the tool in contact with the scene while it is read, a reading is not finite, or the fit refuses a
// sensitivity; the sensitivity is then left as it was.
SensitivityCalibrationResult calibrate_torque_sensitivity(Simulation& sim,
                                                          const SensitivityCalibrationPlan& plan);

}  // namespace vamm::sim
