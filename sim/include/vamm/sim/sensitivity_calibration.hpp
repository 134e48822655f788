#pragma once
// The joint torque sensors' sensitivity calibration as a robot runs it (vamm/torque_sensitivity.hpp):
// a calibration mass hung at the tool, a few poses held at rest, each read without and with the mass,
// and a swing of joint 1 run without and with it. In the simulator the mass is a point mass the physics
// carries (Simulation::set_tool_load); the robot knows it only as its mass m and its centre r from the
// tool point in the tool frame: at rest it exerts [m g; (R r) x m g] at the tool point, in motion
// [m (g - a); (R r) x m (g - a)], a the acceleration of its centre.
#include <vector>

#include "vamm/sim/simulation.hpp"
#include "vamm/torque_sensitivity.hpp"

namespace vamm::sim {

struct SensitivityCalibrationPlan {
  // Arm joint angles held at rest, the base where it stands. The defaults (gen3()) load joints 2-7 each
  // with at least 3 N m of the mass's torque over the set; no weight loads joint 1 (its axis is
  // vertical): the swing below does.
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
  // Joint 1's axis is vertical, so no weight turns it: the mass's inertia must. The arm holds swing_pose
  // but for joint 1, which swings as q_1(t) = swing_pose(0) - swing_amplitude cos(2 pi t / swing_period)
  // from rest at its lower end for swing_cycles periods, once without the mass and once with it. Each
  // instant pairs the two runs' readings (TorqueSensitivityCalibration::add_pose), the mass's wrench
  // taken from its centre's path, twice differentiated. Over whole periods the sensors' one-cycle delay
  // is orthogonal to the swing's torque and drops out of the fit. The defaults (gen3()): 0.3 rad each
  // way over 2 s, at most 0.94 rad/s (Gen3 limit 1.40) and 3 rad/s^2, the mass 0.75 m from the axis:
  // 3.3 N m on joint 1 at the swing's ends. 0 cycles (the default-constructed plan's): no swing, and
  // joint 1 keeps sensitivity 1.
  ArmVector swing_pose = ArmVector::Zero();
  double swing_amplitude = 0.3;
  double swing_period = 2.0;
  int swing_cycles = 0;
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
// or the swing puts the tool in contact with the scene while it is read, a reading is not finite, the
// fit refuses a sensitivity, or the scene has no body "calibration_load" to hang the mass on (wmm.xml
// has it); the sensitivity is then left as it was.
SensitivityCalibrationResult calibrate_torque_sensitivity(Simulation& sim,
                                                          const SensitivityCalibrationPlan& plan);

}  // namespace vamm::sim
