#include "robot_model.hpp"

#include <cmath>
#include <cstring>
#include <utility>

namespace vamm::sim {

Simulation::RobotModel::RobotModel(const mjModel* truth, std::vector<int> bodies)
    : truth_(truth), bodies_(std::move(bodies)) {
  model_ = mj_copyModel(nullptr, truth_);
  data_ = model_ == nullptr ? nullptr : mj_makeData(model_);
  if (data_ == nullptr) {
    if (model_ != nullptr) mj_deleteModel(model_);
    throw SimulationError("cannot allocate the robot's model copy");
  }
}

Simulation::RobotModel::~RobotModel() {
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

void Simulation::RobotModel::randomize(const ModelErrors& errors, std::mt19937_64& random) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::normal_distribution<double> gaussian(0.0, 1.0);
  for (int body : bodies_) {
    const double scale = 1.0 + errors.mass_fraction * unit(random);
    model_->body_mass[body] = truth_->body_mass[body] * scale;
    for (int k = 0; k < 3; ++k)
      model_->body_inertia[3 * body + k] = truth_->body_inertia[3 * body + k] * scale;
    // Uniform direction (normalised Gaussian), magnitude uniform in [0, com_offset].
    double direction[3] = {gaussian(random), gaussian(random), gaussian(random)};
    const double norm =
        std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] + direction[2] * direction[2]);
    const double offset = errors.com_offset * 0.5 * (1.0 + unit(random));
    for (int k = 0; k < 3; ++k)
      model_->body_ipos[3 * body + k] =
          truth_->body_ipos[3 * body + k] + (norm > 0 ? offset * direction[k] / norm : 0.0);
  }
}

void Simulation::RobotModel::set_state(const double* qpos, const double* qvel) {
  std::memcpy(data_->qpos, qpos, sizeof(double) * model_->nq);
  std::memcpy(data_->qvel, qvel, sizeof(double) * model_->nv);
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
  mj_comVel(model_, data_);
}

void Simulation::RobotModel::bias(double* result) { mj_rne(model_, data_, 0, result); }

void Simulation::RobotModel::inverse_dynamics(const double* qacc, double* result) {
  std::memcpy(data_->qacc, qacc, sizeof(double) * model_->nv);
  mj_rne(model_, data_, 1, result);
}

}  // namespace vamm::sim
