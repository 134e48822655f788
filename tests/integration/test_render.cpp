// Offscreen rendering (OSMesa) of the default door scene: the frame shows the scene, the robot appears
// where MuJoCo's own kinematics and the camera's pinhole geometry put it and moves with it, and
// rendering leaves the simulation untouched. Built only with VAMM_SIM_RENDER (and OSMesa).
#include <catch2/catch.hpp>

#ifdef VAMM_HAVE_SIM_RENDER
#include <cmath>
#include <set>
#include <string>

#include "vamm/sim/render.hpp"
#include "vamm/sim/simulation.hpp"

namespace {

using vamm::sim::Camera;
using vamm::sim::Frame;
using vamm::sim::Renderer;
using vamm::sim::Simulation;

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result;
  result.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return result;
}

std::array<int, 3> pixel(const Frame& frame, int column, int row) {
  const std::size_t i = 3 * (static_cast<std::size_t>(row) * frame.width + column);
  return {frame.rgb[i], frame.rgb[i + 1], frame.rgb[i + 2]};
}

// Where a world point lands in the image of MuJoCo's free camera, computed independently of the
// renderer: the camera sits `distance` behind `lookat` along the forward direction given by azimuth
// and elevation, world z is up, and the vertical field of view is the model's <visual><global fovy>.
std::array<double, 2> project(const Camera& camera, const mjModel* model, const double* point, int width,
                              int height) {
  const double pi = 3.14159265358979323846;
  const double az = camera.azimuth * pi / 180.0;
  const double el = camera.elevation * pi / 180.0;
  const double forward[3] = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const double right[3] = {std::sin(az), -std::cos(az), 0.0};  // forward x world z, normalized
  const double up[3] = {right[1] * forward[2] - right[2] * forward[1],
                        right[2] * forward[0] - right[0] * forward[2],
                        right[0] * forward[1] - right[1] * forward[0]};
  double relative[3];
  for (int i = 0; i < 3; ++i) relative[i] = point[i] - (camera.lookat[i] - camera.distance * forward[i]);
  auto dot = [&](const double* a) { return a[0] * relative[0] + a[1] * relative[1] + a[2] * relative[2]; };
  const double focal = 0.5 * height / std::tan(0.5 * model->vis.global.fovy * pi / 180.0);
  const double depth = dot(forward);
  return {0.5 * width + focal * dot(right) / depth, 0.5 * height - focal * dot(up) / depth};
}

int differing_pixels(const Frame& a, const Frame& b) {
  int count = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3)
    if (a.rgb[i] != b.rgb[i] || a.rgb[i + 1] != b.rgb[i + 1] || a.rgb[i + 2] != b.rgb[i + 2]) ++count;
  return count;
}

}  // namespace

TEST_CASE("a frame of the default door scene is not blank") {
  Simulation sim(vamm::sim::SceneSpec::door_opening(), options());
  sim.reset(Simulation::paper_q0());
  Renderer renderer(sim.physics(), 320, 240);
  renderer.set_state(sim.physics());
  const Frame frame = renderer.render();
  REQUIRE(frame.width == 320);
  REQUIRE(frame.height == 240);
  REQUIRE(frame.rgb.size() == 320u * 240u * 3u);
  std::set<int> colours;
  for (std::size_t i = 0; i < frame.rgb.size(); i += 3)
    colours.insert(frame.rgb[i] << 16 | frame.rgb[i + 1] << 8 | frame.rgb[i + 2]);
  // Floor, chassis, arm, door, box, sky, each shaded: far more than a handful of colours.
  CHECK(colours.size() > 200);
}

TEST_CASE("the robot is drawn where MuJoCo's kinematics put it and moves with it") {
  Simulation sim(vamm::sim::SceneSpec::door_opening(), options());
  sim.reset(Simulation::paper_q0());
  const mjModel* m = sim.physics().model();
  const int chassis = sim.physics().require_id(mjOBJ_GEOM, "chassis");
  Renderer renderer(sim.physics(), 320, 240);
  Camera camera;
  camera.lookat = {0.3, 0.0, 0.2};
  camera.distance = 3.0;
  camera.azimuth = 90.0;  // looking along +y, the base's x axis to the image's left-right
  camera.elevation = -60.0;

  renderer.set_state(sim.physics());
  const Frame before = renderer.render(camera);
  const double* centre_before = renderer.data()->geom_xpos + 3 * chassis;
  const auto at_before = project(camera, m, centre_before, 320, 240);

  renderer.set_joint("base_x", 0.6);  // 0.6 m forward: the chassis moves about 60 pixels across
  const Frame after = renderer.render(camera);
  const double* centre_after = renderer.data()->geom_xpos + 3 * chassis;
  REQUIRE(centre_after[0] == Approx(0.6).margin(1e-12));
  const auto at_after = project(camera, m, centre_after, 320, 240);
  REQUIRE(std::abs(at_after[0] - at_before[0]) > 30.0);

  const auto chassis_before = pixel(before, static_cast<int>(at_before[0]), static_cast<int>(at_before[1]));
  const auto chassis_after = pixel(after, static_cast<int>(at_after[0]), static_cast<int>(at_after[1]));
  const auto vacated = pixel(after, static_cast<int>(at_before[0]), static_cast<int>(at_before[1]));
  // The chassis (dark grey, rgba 0.25 0.27 0.30) is at its projected centre in both frames, and the
  // place it left now shows something else (the lighter floor).
  for (int c = 0; c < 3; ++c) CHECK(std::abs(chassis_before[c] - chassis_after[c]) <= 12);
  int change = 0;
  for (int c = 0; c < 3; ++c) change += std::abs(vacated[c] - chassis_before[c]);
  CHECK(change > 60);
  CHECK(differing_pixels(before, after) > 1000);

  // An arm joint alone changes the picture too.
  renderer.set_joint("joint_2", 0.8);
  CHECK(differing_pixels(after, renderer.render(camera)) > 200);
}

TEST_CASE("rendering leaves the simulation it reads untouched") {
  Simulation a(vamm::sim::SceneSpec::door_opening(), options());
  Simulation b(vamm::sim::SceneSpec::door_opening(), options());
  Renderer renderer(a.physics(), 160, 120);
  vamm::sim::ArmVector velocities;
  velocities << 0.2, -0.1, 0.3, 0.1, -0.2, 0.1, 0.3;
  for (Simulation* sim : {&a, &b}) {
    sim->reset(Simulation::paper_q0());
    sim->set_base_rates(vamm::sim::Vector3(0.1, 0.05, 0.02));
    sim->set_arm_velocities(velocities);
  }
  for (int k = 0; k < 50; ++k) {
    renderer.set_state(a.physics());
    (void)renderer.render();
    a.step();
    b.step();
  }
  // Bit-identical: the renderer only read a's data.
  for (int i = 0; i < a.physics().model()->nq; ++i)
    CHECK(a.physics().data()->qpos[i] == b.physics().data()->qpos[i]);
  for (int i = 0; i < a.physics().model()->nv; ++i)
    CHECK(a.physics().data()->qvel[i] == b.physics().data()->qvel[i]);
}

TEST_CASE("bad render requests are refused naming the value") {
  Simulation sim(vamm::sim::SceneSpec::door_opening(), options());
  const mjModel* m = sim.physics().model();
  REQUIRE(m->vis.global.offwidth == 640);
  CHECK_THROWS_WITH(Renderer(sim.physics(), 641, 100),
                    Catch::Contains("641x100") && Catch::Contains("offwidth"));
  CHECK_THROWS_AS(Renderer(sim.physics(), -1, 100), vamm::sim::SimulationError);
  Renderer renderer(sim.physics(), 64, 48);
  Camera named;
  named.name = "no_such_camera";
  CHECK_THROWS_WITH(renderer.render(named), Catch::Contains("no_such_camera"));
  CHECK_THROWS_WITH(renderer.set_joint("no_such_joint", 0.0), Catch::Contains("no_such_joint"));
  // A default-size renderer takes the model's offscreen buffer size.
  Renderer full(sim.physics());
  CHECK(full.width() == 640);
  CHECK(full.height() == 480);
}
#endif
