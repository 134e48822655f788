#pragma once
// Offscreen rendering of a MuJoCo 2.2 scene on the CPU through OSMesa (built when the CMake option
// VAMM_SIM_RENDER is on and OSMesa is found; VAMM_HAVE_SIM_RENDER is then defined).
//
// A Renderer keeps its own mjData. It reads a state (a Physics' or a Simulation's qpos, or joint values
// set one by one, e.g. replayed from a trial log), recomputes the kinematics of that copy and draws it:
// the data a controller steps is never written, so rendering cannot change a trial.
#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vamm/sim/physics.hpp"

namespace vamm::sim {

// An RGB image, rows top-down, 3 bytes a pixel: rgb[3 * (row * width + column) + channel].
struct Frame {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

// A named camera of the model, or (name empty) a free camera orbiting `lookat`: it sits `distance`
// behind lookat along the direction (cos e cos a, cos e sin a, sin e) it looks in. The default frames
// the door scene from behind the robot's right: the WMM, the box and the door.
struct Camera {
  std::string name;
  std::array<double, 3> lookat = {1.2, 0.1, 0.6};
  double distance = 4.0;     // m
  double azimuth = 35.0;     // deg about world z, from x
  double elevation = -28.0;  // deg, negative looks down
};

class Renderer {
 public:
  // An OSMesa context and MuJoCo render context for `model`, which must outlive the renderer. width and
  // height (pixels) must lie within the model's offscreen buffer, <visual><global offwidth offheight>;
  // 0 takes that size. Throws SimulationError naming the value and the limit.
  explicit Renderer(const mjModel* model, int width = 0, int height = 0);
  explicit Renderer(const Physics& physics, int width = 0, int height = 0)
      : Renderer(physics.model(), width, height) {}
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;

  int width() const noexcept;
  int height() const noexcept;

  // The state to draw: qpos and mocap poses of `data` (which must belong to the renderer's model) copied.
  void set_state(const mjData* data);
  // The same from a Physics; one whose model has other sizes (another scene) throws SimulationError.
  void set_state(const Physics& physics);
  // One joint's coordinate (hinge or slide, by name); throws SimulationError for an unknown name or a
  // joint of another type.
  void set_joint(const std::string& name, double value);
  // Back to the model's qpos0.
  void reset();

  // Draws the current state from `camera`; a named camera the model lacks throws SimulationError.
  Frame render(const Camera& camera = Camera());

  // The renderer's own data (kinematics of the state last drawn or set).
  const mjData* data() const noexcept;

 private:
  struct Context;
  std::unique_ptr<Context> context_;
};

}  // namespace vamm::sim
