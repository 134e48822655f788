#pragma once
// The robot's own dynamic model: a copy of the simulated one with the mass and centre-of-mass errors of
// ModelErrors on the arm bodies. It answers what the robot's controller would compute from its model:
// bias torques C(q, q') q' + g(q) and inverse dynamics M(q) q'' + C(q, q') q' + g(q) (rigid bodies only:
// the joint torque sensors sit after the gearing, so rotor inertia is not part of what they see).
#include <mujoco/mujoco.h>

#include <random>
#include <vector>

#include "vamm/sim/simulation.hpp"

namespace vamm::sim {

class Simulation::RobotModel {
 public:
  RobotModel(const mjModel* truth, std::vector<int> bodies);
  ~RobotModel();
  RobotModel(const RobotModel&) = delete;
  RobotModel& operator=(const RobotModel&) = delete;

  // Fresh errors: every listed body's mass scaled, its centre of mass moved.
  void randomize(const ModelErrors& errors, std::mt19937_64& random);

  // The state the next two calls refer to.
  void set_state(const double* qpos, const double* qvel);
  // C q' + g at that state, for all dofs.
  void bias(double* result);
  // M qacc + C q' + g at that state, for all dofs.
  void inverse_dynamics(const double* qacc, double* result);

 private:
  const mjModel* truth_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::vector<int> bodies_;
};

}  // namespace vamm::sim
