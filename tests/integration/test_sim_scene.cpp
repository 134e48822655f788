// Scenes load in MuJoCo 2.2.2, the composed scene equals the static one, and the MJCF arm is the same
// arm as the library's Gen3 chain (independent FK and Jacobians of vamm::MobileManipulator).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/sim/simulation.hpp"

namespace {

const std::string kModels = std::string(VAMM_SOURCE_DIR) + "/sim/models";

using vamm::sim::Simulation;

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result;
  result.models_dir = kModels;
  return result;
}

}  // namespace

TEST_CASE("every scene and model file loads in MuJoCo 2.2.2") {
  REQUIRE(mj_version() == 222);
  for (const char* file :
       {"environment.xml", "wmm.xml", "door.xml", "valve.xml", "scene_door.xml", "scene_hand_guiding.xml"}) {
    INFO(file);
    const vamm::sim::Physics physics = vamm::sim::Physics::from_file(kModels + "/" + file);
    CHECK(physics.model()->opt.timestep > 0);
  }
  const vamm::sim::Physics door = vamm::sim::Physics::from_file(kModels + "/scene_door.xml");
  CHECK(door.model()->nq == 12);
  CHECK(door.model()->nu == 10);
  CHECK(door.model()->opt.integrator == mjINT_EULER);
  CHECK(door.model()->opt.timestep == 0.001);
}

TEST_CASE("a file that does not load gives an error naming the file and MuJoCo's reason") {
  try {
    vamm::sim::Physics::from_file(kModels + "/no_such_scene.xml");
    FAIL("loaded a missing file");
  } catch (const vamm::sim::SimulationError& e) {
    const std::string message = e.what();
    CHECK(message.find("no_such_scene.xml") != std::string::npos);
    CHECK(message.find("FILE_NOT_FOUND") != std::string::npos);
  }
  try {
    vamm::sim::Physics::from_xml("<mujoco><worldbody><geom type=\"box\"/></worldbody></mujoco>",
                                 kModels + "/bad.xml");
    FAIL("loaded a box without size");
  } catch (const vamm::sim::SimulationError& e) {
    CHECK(std::string(e.what()).find("bad.xml") != std::string::npos);
  }
}

TEST_CASE("the composed default door scene is the static scene_door.xml") {
  Simulation composed(vamm::sim::SceneSpec::door_opening(), options());
  Simulation loaded(kModels + "/scene_door.xml", options());
  const mjModel* a = composed.physics().model();
  const mjModel* b = loaded.physics().model();
  REQUIRE(a->nq == b->nq);
  REQUIRE(a->ngeom == b->ngeom);
  REQUIRE(a->nbody == b->nbody);
  composed.reset();
  loaded.reset_keyframe("q0");
  for (int g = 0; g < a->ngeom; ++g) {
    INFO(mj_id2name(a, mjOBJ_GEOM, g));
    for (int k = 0; k < 3; ++k) {
      CHECK(composed.physics().data()->geom_xpos[3 * g + k] ==
            Approx(loaded.physics().data()->geom_xpos[3 * g + k]).margin(1e-9));
      CHECK(a->geom_size[3 * g + k] == Approx(b->geom_size[3 * g + k]).margin(1e-12));
    }
  }
  CHECK(composed.q().isApprox(loaded.q()));
  // The door's resistance as the scene sets it (DoorDynamics' defaults) is door.xml's.
  for (int j = 0; j < a->njnt; ++j) {
    INFO(mj_id2name(a, mjOBJ_JOINT, j));
    CHECK(a->jnt_stiffness[j] == Approx(b->jnt_stiffness[j]).margin(1e-12));
    CHECK(a->qpos_spring[a->jnt_qposadr[j]] == Approx(b->qpos_spring[b->jnt_qposadr[j]]).margin(1e-8));
  }
  for (int v = 0; v < a->nv; ++v) {
    CHECK(a->dof_damping[v] == Approx(b->dof_damping[v]).margin(1e-12));
    CHECK(a->dof_frictionloss[v] == Approx(b->dof_frictionloss[v]).margin(1e-12));
  }
}

TEST_CASE("the tool site at q0 is the paper's x_e0 on the deck, tool z along +x") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  const vamm::Pose<double> tool = sim.tool_pose();
  // REFERENCE section 3: (0.538, -0.025, 0.895) m in the arm-base frame; the mount adds (0.20, 0, 0.30).
  CHECK(tool.position.x() == Approx(0.20 + 0.538).margin(1e-3));
  CHECK(tool.position.y() == Approx(-0.0246).margin(1e-3));
  CHECK(tool.position.z() == Approx(0.30 + 0.895).margin(1e-3));
  Eigen::Matrix3d expected;
  expected << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  CHECK((tool.orientation.toRotationMatrix() - expected).norm() < 1e-9);
}

TEST_CASE("the MJCF robot is the library's mecanum base plus Gen3 chain: same FK and Jacobian everywhere") {
  Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options());
  const vamm::sim::WmmGeometry& geometry = sim.geometry();
  Eigen::Isometry3d mount = Eigen::Isometry3d::Identity();
  mount.translation() = geometry.mount_position;
  mount.linear() = Eigen::AngleAxisd(geometry.mount_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>> wmm(
      sim.mecanum_base(), vamm::gen3_chain<double>(geometry.tool_length), mount);

  for (int trial = 0; trial < 20; ++trial) {
    vamm::sim::Coordinates q = vamm::sim::Coordinates::Random();
    q.head<2>() *= 2.0;
    q(2) *= 3.0;
    q.tail<7>() *= 2.0;
    sim.reset(q);
    REQUIRE(wmm.update(q) == vamm::Status::Ok);
    const vamm::Pose<double> tool = sim.tool_pose();
    CHECK((tool.position - wmm.ee_pose().translation()).norm() < 1e-9);
    CHECK((tool.orientation.toRotationMatrix() - wmm.ee_pose().linear()).norm() < 1e-9);

    // MuJoCo's Jacobian of the tool site over [base x, y, yaw | arm] against J_q of eq. 1.
    const mjModel* m = sim.physics().model();
    Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacp(3, m->nv), jacr(3, m->nv);
    mj_jacSite(m, sim.physics().data(), jacp.data(), jacr.data(), mj_name2id(m, mjOBJ_SITE, "tool"));
    Eigen::Matrix<double, 6, 10> mujoco;
    mujoco << jacp.leftCols<10>(), jacr.leftCols<10>();
    CHECK((mujoco - wmm.generalized_jacobian()).norm() < 1e-9);
    CHECK((sim.arm_jacobian() - wmm.generalized_jacobian().rightCols<7>()).norm() < 1e-9);
  }
}

TEST_CASE("the door stands where the placement puts it and the clearance is the footprint distance") {
  vamm::sim::SceneSpec spec;
  spec.door_placement = vamm::sim::DoorPlacement{3.0, -1.0, 0.3};
  vamm::sim::BoxObstacle box;
  box.x = 1.5;
  box.y = 0.2;
  box.length = 0.4;
  box.width = 0.4;
  spec.obstacles.push_back(box);
  Simulation sim(spec, options());
  const mjModel* m = sim.physics().model();
  const mjData* d = sim.physics().data();
  const int frame = mj_name2id(m, mjOBJ_BODY, "door_frame");
  CHECK(d->xpos[3 * frame] == Approx(3.0));
  CHECK(d->xpos[3 * frame + 1] == Approx(-1.0));
  CHECK(std::atan2(d->xmat[9 * frame + 3], d->xmat[9 * frame]) == Approx(0.3));
  // Chassis half-length 0.36 m at x = 0, box face at 1.5 - 0.2 = 1.3 m: 0.94 m apart (axis-aligned).
  CHECK(sim.base_obstacle_clearance() == Approx(1.3 - 0.36).margin(1e-12));

  // Rotated by 90 degrees the chassis shows its 0.30 m half-width instead.
  vamm::sim::Coordinates q = Simulation::paper_q0();
  q(2) = double(EIGEN_PI) / 2;
  sim.reset(q);
  CHECK(sim.base_obstacle_clearance() == Approx(1.3 - 0.30).margin(1e-9));
  // Driven into the box, the footprints overlap.
  q(0) = 1.2;
  sim.reset(q);
  CHECK(sim.base_obstacle_clearance() == 0.0);

  Simulation empty(vamm::sim::SceneSpec::hand_guiding(), options());
  CHECK(std::isinf(empty.base_obstacle_clearance()));
  CHECK_FALSE(empty.has_door());
}
