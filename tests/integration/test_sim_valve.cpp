// The default valve behaves as valve.xml states and as the library's vamm::Valve describes it: the
// grasp site where the library puts the gripper frame at any valve angle and placement, the stem's
// running friction and damping, and a grasp on the rim that engages only within the capture tolerance.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "grasp_configuration.hpp"
#include "vamm/sim/simulation.hpp"
#include "vamm/valve.hpp"

namespace {

using vamm::sim::Simulation;

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result = vamm::sim::SimulationOptions::ideal();
  result.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return result;
}

int joint_of(const Simulation& sim, const char* name) {
  return mj_name2id(sim.physics().model(), mjOBJ_JOINT, name);
}

// Sets the valve angle and recomputes the kinematics.
void turn_valve(Simulation& sim, double angle) {
  const mjModel* m = sim.physics().model();
  sim.physics().data()->qpos[m->jnt_qposadr[joint_of(sim, "valve_stem")]] = angle;
  sim.physics().synchronize();
}

vamm::Pose<double> grasp_site_pose(const Simulation& sim) {
  const mjData* d = sim.physics().data();
  const int site = mj_name2id(sim.physics().model(), mjOBJ_SITE, "grasp");
  const Eigen::Matrix3d rotation =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat + 9 * site);
  return vamm::Pose<double>{Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * site),
                            Eigen::Quaterniond(rotation)};
}

}  // namespace

TEST_CASE("the valve scene holds the valve and its grasp but no door; door and valve together are refused") {
  Simulation sim(vamm::sim::SceneSpec::valve_turning(), options());
  CHECK(sim.has_valve());
  CHECK(sim.has_grasp());
  CHECK_FALSE(sim.has_door());
  CHECK(sim.valve_angle() == 0.0);
  CHECK(sim.door_angle() == 0.0);

  Simulation alone(vamm::sim::SceneSpec::hand_guiding(), options());
  CHECK_FALSE(alone.has_valve());
  CHECK_FALSE(alone.has_grasp());
  CHECK(std::isinf(alone.grasp_distance()));
  CHECK_FALSE(alone.try_grasp());

  vamm::sim::SceneSpec both = vamm::sim::SceneSpec::valve_turning();
  both.door = true;
  CHECK_THROWS_WITH(vamm::sim::compose_scene_xml(both), Catch::Contains("door and valve"));
}

TEST_CASE("the library's Valve is the MJCF valve: the grasp site's pose at any valve angle and placement") {
  vamm::sim::SceneSpec spec = vamm::sim::SceneSpec::valve_turning();
  vamm::ValveParameters<double> parameters;  // the default valve
  for (int placed = 0; placed < 2; ++placed) {
    if (placed == 1) {
      spec.valve_placement = vamm::sim::ValvePlacement{1.2, 0.3, 2.8};
      parameters.hub_position = Eigen::Vector3d(1.2, 0.3, 1.05);
      parameters.yaw = 2.8;
    }
    Simulation sim(spec, options());
    const vamm::Valve<double> valve(parameters);
    for (double angle : {-2.5, -0.4, 0.0, 0.8, 3.0}) {
      INFO("placement " << placed << ", valve angle " << angle);
      turn_valve(sim, angle);
      CHECK(sim.valve_angle() == angle);
      const vamm::Pose<double> site = grasp_site_pose(sim);
      CHECK((site.position - valve.grasp_position(angle)).norm() < 1e-9);
      CHECK(site.orientation.angularDistance(valve.grasp_orientation(angle)) < 1e-9);
      CHECK(valve.valve_angle_held(site.orientation) == Approx(angle).margin(1e-9));
    }
  }
}

TEST_CASE("the stem carries valve.xml's running friction and damping, which the scene's dynamics set") {
  // The file's own numbers are ValveDynamics' defaults.
  const vamm::sim::Physics file =
      vamm::sim::Physics::from_file(std::string(VAMM_SOURCE_DIR) + "/sim/models/valve.xml");
  const int file_dof = file.model()->jnt_dofadr[file.require_id(mjOBJ_JOINT, "valve_stem")];
  CHECK(file.model()->dof_frictionloss[file_dof] == vamm::sim::ValveDynamics().friction);
  CHECK(file.model()->dof_damping[file_dof] == vamm::sim::ValveDynamics().damping);

  vamm::sim::SceneSpec spec = vamm::sim::SceneSpec::valve_turning();
  spec.valve_dynamics = vamm::sim::ValveDynamics{2.0, 0.8};
  Simulation sim(spec, options());
  const mjModel* m = sim.physics().model();
  mjData* d = sim.physics().data();
  const int dof = m->jnt_dofadr[joint_of(sim, "valve_stem")];
  // A torque about the stem below the friction barely creeps (MuJoCo's friction is a soft constraint);
  // above it the wheel settles at (torque - friction) / damping.
  d->qfrc_applied[dof] = 1.6;
  for (int i = 0; i < 1000; ++i) sim.step();
  CHECK(std::abs(sim.valve_angle()) < 2e-3);
  d->qfrc_applied[dof] = 3.6;
  for (int i = 0; i < 1000; ++i) sim.step();
  CHECK(d->qvel[dof] == Approx((3.6 - 2.0) / 0.8).epsilon(0.01));

  const auto refused = [](vamm::sim::ValveDynamics dynamics, const std::string& message) {
    vamm::sim::SceneSpec bad = vamm::sim::SceneSpec::valve_turning();
    bad.valve_dynamics = dynamics;
    CHECK_THROWS_WITH(Simulation(bad, options()), Catch::Contains(message));
  };
  refused(vamm::sim::ValveDynamics{-1.0, 0.5}, "valve_dynamics.friction = -1");
  refused(vamm::sim::ValveDynamics{1.5, NAN}, "valve_dynamics.damping = nan");
}

TEST_CASE("the grasp engages on the rim only within 1 cm of its frame and holds the wheel to the tool") {
  Simulation sim(vamm::sim::SceneSpec::valve_turning(), options());
  const Eigen::Vector2d base(0.1, 0.0);
  vamm::sim::Coordinates q = vamm::sim::testing::grasp_configuration(sim, base);
  REQUIRE(sim.grasp_distance() < 1e-9);
  REQUIRE(sim.grasp_angle() < 1e-9);
  q(0) -= 0.012;  // base 12 mm back, the tool with it
  sim.reset(q);
  CHECK(sim.grasp_distance() == Approx(0.012).epsilon(1e-6));
  CHECK_FALSE(sim.try_grasp());
  q(0) += 0.004;
  sim.reset(q);
  REQUIRE(sim.try_grasp());
  // Held: the base backs away 5 cm along the stem and the wheel neither turns nor lets the tool go.
  for (int i = 0; i < 2000; ++i) {
    sim.set_base_rates(Eigen::Vector3d(i < 1000 ? -0.05 : 0.0, 0.0, 0.0));
    sim.step();
  }
  CHECK(sim.grasped());
  CHECK(std::abs(sim.valve_angle()) < 0.01);
  CHECK(sim.grasp_distance() < 0.01);
}

namespace {

// The base backs away along the stem at 5 cm/s from a full grip on the rim, for `steps` periods; returns
// the largest weld force measured while grasped.
double back_away(Simulation& sim, int steps) {
  double peak = 0.0;
  for (int i = 0; i < steps && sim.grasped(); ++i) {
    sim.set_base_rates(Eigen::Vector3d(-0.05, 0.0, 0.0));
    sim.step();
    peak = std::max(peak, sim.measurement().grasp_wrench.head<3>().norm());
  }
  return peak;
}

void grasp_at_full_strength(Simulation& sim, const vamm::sim::Coordinates& q) {
  sim.reset(q);
  REQUIRE(sim.try_grasp());
  for (int i = 0; i < 400; ++i) sim.step();  // past the 0.25 s closing time
  REQUIRE(sim.grip_strength() == Approx(1.0));
}

}  // namespace

TEST_CASE("the grip slips when the weld's force exceeds its holding force, and stays open until reset") {
  Simulation sim(vamm::sim::SceneSpec::valve_turning(), options());
  // valve_grasp.xml's figure: two pads, friction 0.5, the 2F-85's 235 N grip.
  CHECK(sim.grip_holding_force() == 235.0);
  // grasp.xml, the door's, states the same gripper.
  CHECK(Simulation(vamm::sim::SceneSpec::door_opening(), options()).grip_holding_force() == 235.0);
  const vamm::sim::Coordinates q = vamm::sim::testing::grasp_configuration(sim, Eigen::Vector2d(0.1, 0.0));

  // The load backing away builds without a holding limit: its peak is the reference for the limit.
  sim.set_grip_holding_force(std::numeric_limits<double>::infinity());
  grasp_at_full_strength(sim, q);
  const double peak = back_away(sim, 1000);
  REQUIRE(sim.grasped());
  REQUIRE(peak > 20.0);

  // A holding force above that peak keeps the grasp through the same motion.
  sim.set_grip_holding_force(1.2 * peak);
  grasp_at_full_strength(sim, q);
  back_away(sim, 1000);
  CHECK(sim.grasped());
  CHECK_FALSE(sim.grasp_slipped());

  // Half of it: the grip lets go at the first measurement above the holding force, not before.
  const double holding = 0.5 * peak;
  sim.set_grip_holding_force(holding);
  grasp_at_full_strength(sim, q);
  double last_held = 0.0;
  for (int i = 0; i < 1000 && sim.grasped(); ++i) {
    last_held = sim.measurement().grasp_wrench.head<3>().norm();
    sim.set_base_rates(Eigen::Vector3d(-0.05, 0.0, 0.0));
    sim.step();
  }
  REQUIRE(sim.grasp_slipped());
  CHECK_FALSE(sim.grasped());
  CHECK(last_held <= holding);
  CHECK(sim.measurement().grasp_wrench.head<3>().norm() > holding);
  // Lost, it is not caught again, even with the tool put back on the rim...
  sim.set_auto_grasp(true);
  const mjModel* m = sim.physics().model();
  sim.physics().data()->qpos[m->jnt_qposadr[joint_of(sim, "base_x")]] = q(0);
  sim.physics().synchronize();
  REQUIRE(sim.grasp_distance() < 0.008);  // within the capture tolerance
  sim.set_base_rates(Eigen::Vector3d::Zero());
  sim.step();
  CHECK_FALSE(sim.grasped());
  CHECK_FALSE(sim.try_grasp());
  // ...until a reset.
  sim.reset(q);
  CHECK_FALSE(sim.grasp_slipped());
  CHECK(sim.try_grasp());
}

TEST_CASE("a grip holding force that is not positive is refused with the value named") {
  Simulation sim(vamm::sim::SceneSpec::valve_turning(), options());
  for (double bad : {0.0, -10.0, std::nan("")}) {
    try {
      sim.set_grip_holding_force(bad);
      FAIL("accepted " << bad);
    } catch (const vamm::sim::SimulationError& error) {
      CHECK_THAT(error.what(), Catch::Contains("grip holding force") && Catch::Contains(std::to_string(bad)));
    }
  }
  CHECK(sim.grip_holding_force() == 235.0);
}
