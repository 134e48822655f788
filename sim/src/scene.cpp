#include "vamm/sim/scene.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#include "vamm/sim/physics.hpp"

namespace vamm::sim {

std::string default_models_dir() {
  if (const char* overridden = std::getenv("VAMM_MODELS_DIR"); overridden != nullptr && *overridden != '\0')
    return overridden;
  return VAMM_SIM_MODELS_DIR;
}

SceneSpec SceneSpec::door_opening() {
  SceneSpec spec;
  spec.door = true;
  BoxObstacle box;
  box.x = 0.95;
  spec.obstacles.push_back(box);
  return spec;
}

SceneSpec SceneSpec::hand_guiding() {
  SceneSpec spec;
  spec.door = false;
  return spec;
}

SceneSpec SceneSpec::valve_turning() {
  SceneSpec spec;
  spec.door = false;
  spec.valve = true;
  return spec;
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g", value);
  return text;
}

std::string obstacle_geom(const BoxObstacle& box, std::size_t index) {
  return "    <geom name=\"obstacle_" + std::to_string(index) + "\" type=\"box\" pos=\"" + number(box.x) +
         " " + number(box.y) + " " + number(box.height / 2) + "\" euler=\"0 0 " + number(box.yaw) +
         "\" size=\"" + number(box.length / 2) + " " + number(box.width / 2) + " " + number(box.height / 2) +
         "\" contype=\"1\" conaffinity=\"1\" rgba=\"0.7 0.3 0.2 1\"/>\n";
}

}  // namespace

std::string compose_scene_xml(const SceneSpec& spec) {
  std::string xml =
      "<mujoco model=\"vamm_scene\">\n  <include file=\"environment.xml\"/>\n  <include file=\"wmm.xml\"/>\n";
  if (spec.door && spec.valve)
    throw SimulationError("scene: door and valve are both set, but a scene holds one grasped mechanism");
  if (spec.door) xml += "  <include file=\"door.xml\"/>\n  <include file=\"grasp.xml\"/>\n";
  if (spec.valve) xml += "  <include file=\"valve.xml\"/>\n  <include file=\"valve_grasp.xml\"/>\n";
  if (!spec.obstacles.empty()) {
    xml += "  <worldbody>\n";
    for (std::size_t i = 0; i < spec.obstacles.size(); ++i) xml += obstacle_geom(spec.obstacles[i], i);
    xml += "  </worldbody>\n";
  }
  return xml + "</mujoco>\n";
}

}  // namespace vamm::sim
