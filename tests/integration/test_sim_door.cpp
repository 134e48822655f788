// The default door behaves as door.xml states: closer law, latch that holds against a push until the
// lever passes 35 degrees, a grasp that engages only within 1 cm and 5 degrees and then transmits force
// without a spike, a panel that clears its frame.
#include <catch2/catch.hpp>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <string>

#include "grasp_configuration.hpp"
#include "vamm/sim/simulation.hpp"

namespace {

using vamm::sim::Simulation;
using vamm::sim::Vector6;

constexpr double kDegree = 3.14159265358979323846 / 180.0;

vamm::sim::SimulationOptions options() {
  vamm::sim::SimulationOptions result = vamm::sim::SimulationOptions::ideal();
  result.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  return result;
}

// The door alone in front of the robot (no obstacle, which the base would overlap at the handle).
vamm::sim::SceneSpec door_only() {
  vamm::sim::SceneSpec spec;
  spec.door = true;
  return spec;
}

int dof_of(const Simulation& sim, const char* joint) {
  const mjModel* m = sim.physics().model();
  return m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, joint)];
}

// Arm configuration, with the base parked before the handle, whose tool frame is the lever's grasp frame
// turned by `turn` (a rotation vector in the grasp frame's axes) about the grasp point.
vamm::sim::Coordinates grasp_configuration(Simulation& sim,
                                           const Eigen::Vector3d& turn = Eigen::Vector3d::Zero()) {
  return vamm::sim::testing::grasp_configuration(sim, Eigen::Vector2d(1.38, 0.025), turn);
}

void hold(Simulation& sim, const vamm::sim::ArmVector& target) {
  sim.set_arm_velocities(5.0 * (target - sim.arm_positions()));
}

}  // namespace

TEST_CASE("the hinge carries the stated closer, damping and friction loss") {
  Simulation sim(door_only(), options());
  const mjModel* m = sim.physics().model();
  const int hinge = mj_name2id(m, mjOBJ_JOINT, "door_hinge");
  CHECK(m->dof_damping[dof_of(sim, "door_hinge")] == 2.0);
  CHECK(m->dof_frictionloss[dof_of(sim, "door_hinge")] == 0.5);
  // Closer torque at rest: -(4 + 3 theta), from the joint spring.
  mjData* d = sim.physics().data();
  for (double angle : {0.0, 0.5, 1.2}) {
    d->qpos[m->jnt_qposadr[hinge]] = angle;
    sim.physics().synchronize();
    mj_passive(m, d);
    CHECK(d->qfrc_passive[dof_of(sim, "door_hinge")] == Approx(-(4.0 + 3.0 * angle)).epsilon(1e-6));
  }
  // Lever return spring: -(0.5 + 1.0 phi).
  const int lever = mj_name2id(m, mjOBJ_JOINT, "lever_hinge");
  d->qpos[m->jnt_qposadr[lever]] = 0.6;
  sim.physics().synchronize();
  mj_passive(m, d);
  CHECK(d->qfrc_passive[dof_of(sim, "lever_hinge")] == Approx(-(0.5 + 0.6)).epsilon(1e-6));
}

TEST_CASE("the scene's door dynamics set the closer, the hinge's dissipation and the lever's spring") {
  vamm::sim::SceneSpec spec = door_only();
  spec.door_dynamics = vamm::sim::DoorDynamics::without_closer();
  spec.door_dynamics.hinge_damping = 1.0;
  spec.door_dynamics.hinge_friction = 0.3;
  spec.door_dynamics.lever_preload = 0.25;
  spec.door_dynamics.lever_rate = 0.5;
  spec.door_dynamics.lever_damping = 0.01;
  Simulation sim(spec, options());
  const mjModel* m = sim.physics().model();
  mjData* d = sim.physics().data();
  CHECK(m->dof_damping[dof_of(sim, "door_hinge")] == 1.0);
  CHECK(m->dof_frictionloss[dof_of(sim, "door_hinge")] == 0.3);
  CHECK(m->dof_damping[dof_of(sim, "lever_hinge")] == 0.01);
  // MuJoCo's passive force at rest is the reference: no closer torque at any angle, the lever's
  // -(0.25 + 0.5 phi).
  const int hinge = mj_name2id(m, mjOBJ_JOINT, "door_hinge");
  const int lever = mj_name2id(m, mjOBJ_JOINT, "lever_hinge");
  for (double angle : {0.0, 0.5, 1.2}) {
    d->qpos[m->jnt_qposadr[hinge]] = angle;
    d->qpos[m->jnt_qposadr[lever]] = 0.5 * angle;
    sim.physics().synchronize();
    mj_passive(m, d);
    CHECK(d->qfrc_passive[dof_of(sim, "door_hinge")] == Approx(0.0).margin(1e-12));
    CHECK(d->qfrc_passive[dof_of(sim, "lever_hinge")] == Approx(-(0.25 + 0.25 * angle)).epsilon(1e-9));
  }
}

TEST_CASE("bad door dynamics are refused at construction, naming the field") {
  const auto refused = [](vamm::sim::DoorDynamics dynamics, const std::string& field) {
    vamm::sim::SceneSpec spec = door_only();
    spec.door_dynamics = dynamics;
    try {
      Simulation sim(spec, options());
      FAIL("accepted door_dynamics with a bad " << field);
    } catch (const vamm::sim::SimulationError& e) {
      CHECK(std::string(e.what()).find("door_dynamics." + field) != std::string::npos);
    }
  };
  vamm::sim::DoorDynamics dynamics;
  dynamics.closer_rate = -1.0;
  refused(dynamics, "closer_rate");
  dynamics = vamm::sim::DoorDynamics();
  dynamics.hinge_friction = std::nan("");
  refused(dynamics, "hinge_friction");
  dynamics = vamm::sim::DoorDynamics();
  dynamics.lever_rate = 0.0;  // the 0.5 N m preload stays: a spring needs a rate
  refused(dynamics, "lever_preload");
  dynamics = vamm::sim::DoorDynamics();
  dynamics.lever_damping = -0.1;
  refused(dynamics, "lever_damping");
}

TEST_CASE("the latch holds the door against a push until the lever passes 35 degrees, then it swings") {
  Simulation sim(door_only(), options());
  mjData* d = sim.physics().data();
  const int hinge = dof_of(sim, "door_hinge");
  const int lever = dof_of(sim, "lever_hinge");
  // 30 N at the handle, 0.8 m from the hinge, in the opening direction: 24 N m against the closer's 4.
  auto push = [&](double lever_torque) {
    d->qfrc_applied[hinge] = 24.0;
    d->qfrc_applied[lever] = lever_torque;
  };
  REQUIRE(sim.latched());
  for (int k = 0; k < 1000; ++k) {
    push(0.0);
    sim.step();
  }
  CHECK(sim.door_angle() < 0.002);
  CHECK(sim.latched());

  // 0.9 N m on the lever, ramped in, turns it to about 30 degrees (return spring 0.5 + 1.0 phi, less
  // the lever's own weight, 0.3 kg at 0.05 m): still latched.
  for (int k = 0; k < 1000; ++k) {
    push(0.9 * std::min(1.0, k / 500.0));
    sim.step();
  }
  CHECK(sim.lever_angle() > 20.0 * kDegree);
  CHECK(sim.lever_angle() < 35.0 * kDegree);
  CHECK(sim.latched());
  CHECK(sim.door_angle() < 0.002);

  // Past 35 degrees the latch lets go and the push swings the door open.
  for (int k = 0; k < 1000; ++k) {
    push(1.5);
    sim.step();
  }
  CHECK(sim.lever_angle() > 35.0 * kDegree);
  CHECK_FALSE(sim.latched());
  CHECK(sim.door_angle() > 0.3);

  // Let go of everything: the closer brings the door back and the latch snaps in.
  for (int k = 0; k < 15000 && !sim.latched(); ++k) {
    push(0.0);
    d->qfrc_applied[hinge] = 0.0;
    sim.step();
  }
  CHECK(sim.latched());
  CHECK(sim.door_angle() < 0.5 * kDegree);
}

TEST_CASE("the grasp engages only within 1 cm and 5 degrees about the approach axis of the grasp frame") {
  Simulation sim(door_only(), options());
  const vamm::sim::Coordinates at_handle = grasp_configuration(sim);
  REQUIRE(sim.grasp_distance() < 1e-9);
  REQUIRE(sim.grasp_angle() < 1e-9);

  vamm::sim::Coordinates q = at_handle;
  q(0) -= 0.012;  // base 12 mm back: the tool point follows rigidly
  sim.reset(q);
  CHECK(sim.grasp_distance() == Approx(0.012).epsilon(1e-6));
  CHECK_FALSE(sim.try_grasp());
  CHECK_FALSE(sim.grasped());

  q = at_handle;
  q(9) += 7.0 * kDegree;  // joint 7 turns the tool about its own axis, through the tool point
  sim.reset(q);
  CHECK(sim.grasp_distance() < 1e-9);
  CHECK(sim.grasp_angle() == Approx(7.0 * kDegree).epsilon(1e-6));
  CHECK_FALSE(sim.try_grasp());

  q = at_handle;
  q(0) -= 0.008;
  q(9) += 4.0 * kDegree;
  sim.reset(q);
  CHECK(sim.try_grasp());
  CHECK(sim.grasped());
  sim.release_grasp();
  CHECK_FALSE(sim.grasped());
}

TEST_CASE("the grasp takes a cross grip of up to 20 degrees about the closing and the bar axes") {
  Simulation sim(door_only(), options());
  struct Case {
    Eigen::Vector3d turn;
    bool engages;
  };
  const Case cases[] = {
      {Eigen::Vector3d(15.0, 0.0, 0.0) * kDegree, true},  // the bar crosses the pads
      {Eigen::Vector3d(-15.0, 0.0, 0.0) * kDegree, true},
      {Eigen::Vector3d(0.0, 15.0, 0.0) * kDegree, true},    // about the round bar itself
      {Eigen::Vector3d(12.0, -12.0, 3.0) * kDegree, true},  // 17 deg in all, each within its bound
      {Eigen::Vector3d(24.0, 0.0, 0.0) * kDegree, false},
      {Eigen::Vector3d(0.0, -24.0, 0.0) * kDegree, false},
      {Eigen::Vector3d(10.0, 0.0, 7.0) * kDegree, false},  // 12 deg in all, but 7 about the approach axis
  };
  for (const Case& c : cases) {
    CAPTURE(c.turn.transpose() / kDegree);
    grasp_configuration(sim, c.turn);
    REQUIRE(sim.grasp_distance() < 1e-9);
    // The turn reads back in the grasp frame's axes, independently of how the arm reached it.
    CHECK((sim.grasp_rotation() - c.turn).norm() < 1e-9);
    CHECK(sim.grasp_angle() == Approx(c.turn.norm()).epsilon(1e-9));
    CHECK(sim.try_grasp() == c.engages);
    CHECK(sim.grasped() == c.engages);
    sim.release_grasp();
  }
}

// Largest grasp force within `window` s after engaging on a tool that arrives at 3 cm/s along its z axis
// (into the latched door) and is then held where it engaged, as phase C holds the grasp pose.
double engagement_peak_force(Simulation& sim, double window) {
  grasp_configuration(sim);
  const Vector6 arrival =
      (Vector6() << 0.03 * sim.tool_pose().orientation.toRotationMatrix().col(2), Eigen::Vector3d::Zero())
          .finished();
  const vamm::sim::ArmVector approach =
      sim.arm_jacobian().jacobiSvd(Eigen::ComputeFullU | Eigen::ComputeFullV).solve(arrival);
  for (int k = 0; k < 100; ++k) {
    sim.set_arm_velocities(approach);
    sim.step();
  }
  REQUIRE(sim.try_grasp());
  const vamm::sim::ArmVector engaged_at = sim.arm_positions();
  double peak = 0.0;
  for (int k = 0; k < int(window / sim.control_period()); ++k) {
    hold(sim, engaged_at);
    sim.step();
    peak = std::max(peak, sim.measurement().grasp_wrench.head<3>().norm());
  }
  return peak;
}

TEST_CASE("the grip builds over the gripper's closing time instead of stopping the tool at once") {
  Simulation sim(door_only(), options());
  REQUIRE(sim.grip_closing_time() == 0.25);  // grasp.xml
  const mjModel* m = sim.physics().model();
  const int weld = mj_name2id(m, mjOBJ_EQUALITY, "grasp");
  const double full_impedance[2] = {0.9, 0.95};  // MuJoCo's default solimp, which grasp.xml keeps
  CHECK(sim.grip_strength() == 0.0);

  // The strength follows the minimum-jerk profile: 0 at engagement, 1/2 halfway, 1 from the closing time.
  grasp_configuration(sim);
  const vamm::sim::ArmVector arm = sim.arm_positions();
  REQUIRE(sim.try_grasp());
  CHECK(sim.grip_strength() == 0.0);
  for (int k = 0; k < 125; ++k) {
    hold(sim, arm);
    sim.step();
  }
  CHECK(sim.grip_strength() == Approx(0.5).margin(1e-9));
  for (int k = 0; k < 200; ++k) {
    hold(sim, arm);
    sim.step();
  }
  CHECK(sim.grip_strength() == 1.0);
  CHECK(m->eq_solref[mjNREF * weld] == Approx(0.01).epsilon(1e-12));  // grasp.xml's solref 0.01 1
  CHECK(m->eq_solref[mjNREF * weld + 1] == Approx(1.0).epsilon(1e-12));
  CHECK(m->eq_solimp[mjNIMP * weld] == Approx(full_impedance[0]).epsilon(1e-12));
  CHECK(m->eq_solimp[mjNIMP * weld + 1] == Approx(full_impedance[1]).epsilon(1e-12));
  sim.release_grasp();
  CHECK(sim.grip_strength() == 0.0);

  // Engaged on a tool still moving at 3 cm/s, an instant full-strength weld stops it within its 10 ms
  // time constant: a spike. The closing grip takes the same motion up over its closing time.
  const double closing = engagement_peak_force(sim, 0.03);
  sim.set_grip_closing_time(0.0);
  const double instant = engagement_peak_force(sim, 0.03);
  INFO("peak grasp force in the first 30 ms: closing grip " << closing << " N, instant " << instant << " N");
  CHECK(instant > 5.0);
  CHECK(closing < 0.2 * instant);

  CHECK_THROWS_WITH(sim.set_grip_closing_time(-0.1), Catch::Contains("-0.1"));
  CHECK_THROWS_WITH(sim.set_grip_closing_time(std::nan("")), Catch::Contains("finite"));
}

TEST_CASE("an engaged grasp transmits force to the lever without a spike") {
  Simulation sim(door_only(), options());
  vamm::sim::Coordinates q = grasp_configuration(sim);
  q(0) -= 0.006;  // grasp 6 mm off the nominal frame: the weld must hold this offset, not pull it in
  sim.reset(q);
  const vamm::sim::ArmVector arm = sim.arm_positions();

  double before = 0.0, after = 0.0;
  for (int k = 0; k < 600; ++k) {
    if (k == 300) REQUIRE(sim.try_grasp());
    hold(sim, arm);
    sim.step();
    const double force = sim.measurement().true_wrench.head<3>().norm();
    (k < 300 ? before : after) = std::max(k < 300 ? before : after, force);
  }
  CHECK(before < 0.05);
  CHECK(after < 0.5);
  CHECK(sim.grasp_distance() == Approx(0.006).margin(5e-4));

  // Turning the lever (2 N m on its axis, beyond its 0.5 N m preload) now pulls on the robot: the weld
  // holds the lever where the arm holds the tool, and the tool feels the lever's pull.
  const int lever = dof_of(sim, "lever_hinge");
  for (int k = 0; k < 1000; ++k) {
    sim.physics().data()->qfrc_applied[lever] = 2.0 * std::min(1.0, k / 300.0);
    hold(sim, arm);
    sim.step();
  }
  CHECK(sim.lever_angle() < 3.0 * kDegree);
  const vamm::sim::Measurement& m = sim.measurement();
  INFO("true " << m.true_wrench.transpose() << "\nestimate " << m.estimated_wrench.transpose() << "\nsensor "
               << m.sensor_wrench.transpose());
  CHECK(m.grasp_wrench.head<3>().norm() > 5.0);
  CHECK(m.true_wrench == m.grasp_wrench);
  // The joint-torque estimate (ideal model) and the weld's constraint wrench agree; the site sensor's
  // force does too, its torque not (MuJoCo 2.2.2 books the weld's torque wrongly in it).
  CHECK((m.estimated_wrench - m.true_wrench).norm() < 1e-6);
  CHECK((m.sensor_wrench - m.true_wrench).head<3>().norm() < 0.1);
  CHECK((m.sensor_wrench - m.true_wrench).tail<3>().norm() > 1.0);

  // Released, the same torque swings the lever down through the finger boxes, which do not collide with
  // the lever (grasp.xml: the weld is the whole grip): nothing acts on the tool any more, as the
  // estimate and the site sensor confirm.
  sim.release_grasp();
  for (int k = 0; k < 1000; ++k) {
    hold(sim, arm);
    sim.step();
  }
  const vamm::sim::Measurement& released = sim.measurement();
  INFO("true " << released.true_wrench.transpose() << "\nsensor " << released.sensor_wrench.transpose());
  CHECK(sim.lever_angle() > 5.0 * kDegree);
  CHECK(released.grasp_wrench.norm() == 0.0);
  CHECK(released.contact_wrench.norm() == 0.0);
  CHECK(released.estimated_wrench.norm() < 1e-6);
  CHECK(released.sensor_wrench.norm() < 0.01);  // static compensation only
}

TEST_CASE("a weld switched on without the engagement pose would yank the tool (the reason for it)") {
  Simulation sim(door_only(), options());
  grasp_configuration(sim);
  const vamm::sim::ArmVector arm = sim.arm_positions();
  mjModel* m = sim.physics().model();
  // MuJoCo 2.2.2's compiled eq_data holds the relative pose at qpos0: the tool 1.5 m from the handle.
  m->eq_active[mj_name2id(m, mjOBJ_EQUALITY, "grasp")] = 1;
  sim.physics().synchronize();
  double peak = 0.0;
  for (int k = 0; k < 50; ++k) {
    hold(sim, arm);
    sim.step();
    peak = std::max(peak, sim.measurement().true_wrench.head<3>().norm());
  }
  CHECK(peak > 100.0);
}

TEST_CASE("the panel clears the door frame from closed to within a degree of the door stop") {
  // The hinge axis lies on the panel's edge on the opening side (door.xml), so the hinge edge turns away
  // from the jamb. MuJoCo's own collision detection is the reference: no panel-wall contact from closed
  // to 99 deg; at 99.5 deg the panel's face meets the hinge-side jamb's edge, just before the 100 deg
  // stop, as a door opened fully against its frame. (With the axis on the panel's mid-plane the far
  // corner met the hinge-side wall at about 31 degrees.)
  Simulation sim(door_only(), options());
  mjModel* m = sim.physics().model();
  mjData* d = sim.physics().data();
  const int hinge = mj_name2id(m, mjOBJ_JOINT, "door_hinge");
  const int panel = mj_name2id(m, mjOBJ_GEOM, "panel");
  REQUIRE(hinge >= 0);
  REQUIRE(panel >= 0);
  const double upper = m->jnt_range[2 * hinge + 1];
  for (double angle = 0.0; angle <= upper - kDegree; angle += 0.5 * kDegree) {
    sim.reset();
    d->qpos[m->jnt_qposadr[hinge]] = angle;
    mj_forward(m, d);
    int touching = 0;
    for (int c = 0; c < d->ncon; ++c)
      if (d->contact[c].geom1 == panel || d->contact[c].geom2 == panel) ++touching;
    INFO("door angle " << angle / kDegree << " deg");
    CHECK(touching == 0);
  }
}
