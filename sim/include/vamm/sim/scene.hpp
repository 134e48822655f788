#pragma once
// Scenes composed from the model files in sim/models: the WMM, optionally the default door or the default
// valve, and box obstacles on the ground placed by parameters. compose_scene_xml() writes the top-level
// MJCF that includes the model files; Simulation loads it, then places the door or the valve and sets its
// dynamics.
#include <string>
#include <vector>

namespace vamm::sim {

// The models directory compiled in (the source tree's sim/models), unless the environment variable
// VAMM_MODELS_DIR names another; every loader also takes an explicit directory.
std::string default_models_dir();

// A box standing on the floor: centre (x, y) in the world, yaw about z, full side lengths (m).
struct BoxObstacle {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  double length = 0.3;  // along its own x
  double width = 0.5;   // along its own y
  double height = 0.25;
};

// Where the door's hinge axis meets the floor, and the door frame's yaw (door.xml explains its axes).
struct DoorPlacement {
  double x = 2.2;
  double y = 0.7;
  double yaw = -1.5707963267948966;
};

// The door's resistance, set on the loaded model: the closer, a hinge spring that always closes (its torque
// is -(closer_preload + closer_rate * angle)), the hinge's viscous damping and dry friction, and the
// lever's return spring (-(lever_preload + lever_rate * angle)) and damping. The defaults are door.xml's,
// an interior door with a closer (the file gives their reasons; a test holds the two equal);
// without_closer() is the same door with none, as most residential doors hang. A preload needs a
// positive rate: MuJoCo's joint spring is a rate about a reference angle, which sits at -preload / rate.
struct DoorDynamics {
  double closer_preload = 4.0;   // N m at closed
  double closer_rate = 3.0;      // N m/rad
  double hinge_damping = 2.0;    // N m s/rad
  double hinge_friction = 0.5;   // N m
  double lever_preload = 0.5;    // N m at rest, holding the lever against its stop and its own weight
  double lever_rate = 1.0;       // N m/rad
  double lever_damping = 0.02;   // N m s/rad

  static DoorDynamics without_closer() {
    DoorDynamics dynamics;
    dynamics.closer_preload = 0.0;
    dynamics.closer_rate = 0.0;
    return dynamics;
  }
};

// Where the valve stands: the floor point below its hub, and the yaw of its stem axis out of the valve
// (valve.xml explains its axes). The default faces a robot at the origin looking along +x.
struct ValvePlacement {
  double x = 0.85;
  double y = 0.0;
  double yaw = 3.141592653589793;
};

// The valve's resistance, set on the loaded model: the stem's dry friction (running torque) and viscous
// damping. The defaults are valve.xml's, a DN50 gate valve off its seat (the file gives their reasons; a
// test holds the two equal).
struct ValveDynamics {
  double friction = 1.5;  // N m
  double damping = 0.5;   // N m s/rad
};

// A scene holds the door or the valve, not both: each brings its own grasp (the "grasp" weld and site).
struct SceneSpec {
  bool door = true;
  DoorPlacement door_placement;
  DoorDynamics door_dynamics;
  bool valve = false;
  ValvePlacement valve_placement;
  ValveDynamics valve_dynamics;
  std::vector<BoxObstacle> obstacles;

  // The door-opening scene of scene_door.xml: door ahead, one box on the straight path to it.
  static SceneSpec door_opening();
  // The hand-guiding scene of scene_hand_guiding.xml: the WMM alone.
  static SceneSpec hand_guiding();
  // The valve-turning scene: the default valve ahead, no door, no obstacles.
  static SceneSpec valve_turning();
};

// The top-level MJCF text of a scene; its <include> files are resolved next to the file it is loaded as
// (Physics::from_xml with a path inside the models directory). Throws SimulationError for a spec with
// both the door and the valve.
std::string compose_scene_xml(const SceneSpec& spec);

}  // namespace vamm::sim
