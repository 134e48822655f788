#pragma once
// A MuJoCo 2.2 model and its data, loaded from an MJCF file or text, stepped with divergence detection.
// The step is split the way mj_step1 / mj_step2 split it, so that a caller can act between the
// dynamics of one step and the kinematics of the next (read measurements that belong to the state the
// dynamics were computed at, set controls from the new state). Between calls the data always holds the
// kinematics, collisions and velocity-dependent terms of the current state.
#include <mujoco/mujoco.h>

#include "vamm/error.hpp"

#include <stdexcept>
#include <string>

namespace vamm::sim {

// A model that cannot be loaded, lacks an element the harness needs, or options that do not fit it:
// a configuration error like any other of the library (vamm::Error, so Python sees ValueError). The
// message names the file and, for MuJoCo's own load errors, repeats MuJoCo's message.
class SimulationError : public vamm::Error {
 public:
  using vamm::Error::Error;
};

// MuJoCo met a NaN, Inf or huge value in qpos, qvel or qacc. MuJoCo 2.2 would reset the data and carry
// on with only a warning counter; here the step throws and the object refuses further steps until reset.
// A failure of the run, not of the configuration: a std::runtime_error (Python RuntimeError).
class DivergenceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Physics {
 public:
  // Loads an MJCF file; the error names the file and repeats MuJoCo's message.
  static Physics from_file(const std::string& path);
  // Loads MJCF text as if it were the file at `path`: its <include> files resolve next to `path`.
  static Physics from_xml(const std::string& xml, const std::string& path);

  Physics(Physics&& other) noexcept;
  Physics& operator=(Physics&& other) noexcept;
  Physics(const Physics&) = delete;
  Physics& operator=(const Physics&) = delete;
  ~Physics();

  const mjModel* model() const noexcept { return model_; }
  mjModel* model() noexcept { return model_; }
  const mjData* data() const noexcept { return data_; }
  mjData* data() noexcept { return data_; }
  const std::string& source() const noexcept { return source_; }
  double timestep() const noexcept { return model_->opt.timestep; }
  double time() const noexcept { return data_->time; }
  bool diverged() const noexcept { return diverged_; }

  // Back to qpos0 (or a keyframe), zero velocity; clears the divergence flag.
  void reset();
  void reset_keyframe(const std::string& name);
  // After writing qpos / qvel by hand: recompute everything that depends on them.
  void synchronize();

  // Dynamics of the current state (actuation, constraints, accelerations, acceleration sensors) and the
  // integration to the next state. Afterwards qacc, qfrc_*, sensordata and all kinematics still belong
  // to the state before the integration; only time, qpos, qvel, act have advanced.
  void step_dynamics();
  // Kinematics, collisions and velocity terms of the (new) current state.
  void step_kinematics();
  // Both: one full physics step, equal to mj_step.
  void step();

  int id(mjtObj type, const std::string& name) const;          // -1 if absent
  int require_id(mjtObj type, const std::string& name) const;  // throws SimulationError if absent

 private:
  Physics(mjModel* model, std::string source);
  void check(const char* stage, double time);

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::string source_;
  bool diverged_ = false;
  int warnings_seen_[mjNWARNING] = {};
};

}  // namespace vamm::sim
