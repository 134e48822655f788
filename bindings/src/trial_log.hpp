#pragma once
// The closed-loop runner's TrialLog as a dict of numpy arrays (one row per control cycle), shared by
// vamm.sim.run_trial (bind_sim.cpp) and vamm.sim.run_door_trial (bind_door_trial.cpp).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>

#include <vector>

#include "vamm/sim/runner.hpp"

namespace vamm::python::trial_log {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <typename Vector_>
RowMatrix stack(const std::vector<Vector_>& rows) {
  RowMatrix matrix(static_cast<Eigen::Index>(rows.size()), rows.empty() ? 0 : rows.front().size());
  for (std::size_t i = 0; i < rows.size(); ++i)
    matrix.row(static_cast<Eigen::Index>(i)) = rows[i].transpose();
  return matrix;
}

template <typename Scalar_>
Eigen::VectorXd column(const std::vector<Scalar_>& values) {
  Eigen::VectorXd result(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) result(static_cast<Eigen::Index>(i)) = double(values[i]);
  return result;
}

inline pybind11::dict to_dict(const vamm::sim::TrialLog& log) {
  pybind11::dict d;
  d["time"] = column(log.time);
  d["q"] = stack(log.q);
  d["command"] = stack(log.command);
  d["tool_pose"] = stack(log.tool_pose);
  d["reference_pose"] = stack(log.reference_pose);
  d["compliant_pose"] = stack(log.compliant_pose);
  d["ee_error"] = stack(log.ee_error);
  d["base_reference"] = stack(log.base_reference);
  d["base_error"] = stack(log.base_error);
  d["estimated_wrench"] = stack(log.estimated_wrench);
  d["true_wrench"] = stack(log.true_wrench);
  d["sensor_wrench"] = stack(log.sensor_wrench);
  d["alpha"] = stack(log.alpha);
  d["stiffness"] = stack(log.stiffness);
  d["damping"] = stack(log.damping);
  d["mass"] = stack(log.mass);
  d["tank_energy"] = column(log.tank_energy);
  d["door_angle"] = column(log.door_angle);
  d["lever_angle"] = column(log.lever_angle);
  d["clearance"] = column(log.clearance);
  d["grasped"] = column(log.grasped);
  d["latched"] = column(log.latched);
  // Wall-clock seconds in each part of the loop over the trial (vamm::sim::LoopTimes).
  d["loop_reference_s"] = log.times.reference;
  d["loop_controller_s"] = log.times.controller;
  d["loop_physics_s"] = log.times.physics;
  d["loop_logging_s"] = log.times.logging;
  d["status"] = log.status;
  d["diverged"] = log.diverged;
  d["message"] = log.message;
  return d;
}

}  // namespace vamm::python::trial_log
