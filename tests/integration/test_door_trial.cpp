// The door trial in C++ (sim/include/vamm/sim/door_trial.hpp): with the door experiment's defaults the
// task succeeds by Table 5's criteria, each checked against the scene itself (MuJoCo's hinge and weld
// state, the box's footprint, the true door's handle), and a bad configuration is refused naming its field.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "vamm/sim/door_trial.hpp"

namespace {

using vamm::DoorPhase;
using vamm::sim::DoorTrialConfig;
using vamm::sim::Simulation;

constexpr double kDegree = 3.14159265358979323846 / 180.0;
const Eigen::Vector2d kBox(0.7, -0.35);  // scenario 1's nominal box (config.py)
constexpr double kBoxSize = 0.3;

Simulation door_scene(std::uint64_t seed) {
  vamm::sim::SimulationOptions options;
  options.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  options.seed = seed;
  return Simulation(vamm::sim::door_trial_scene(kBox, kBoxSize), options);
}

// Distance between the chassis footprint (MuJoCo's "chassis" box, half sizes a, b, centred on the base
// at x, y, yaw theta) and the true box, by their axis-aligned extents: exact at theta = 0, the task's
// constant yaw, and a lower bound otherwise (the chassis's axis-aligned bounding box).
double chassis_to_box(const vamm::sim::Coordinates& q, const Simulation& sim) {
  const mjModel* m = sim.physics().model();
  const int chassis = mj_name2id(m, mjOBJ_GEOM, "chassis");
  const double a = m->geom_size[3 * chassis], b = m->geom_size[3 * chassis + 1];
  const double c = std::abs(std::cos(q(2))), s = std::abs(std::sin(q(2)));
  const double hx = c * a + s * b;
  const double hy = s * a + c * b;
  const double dx = std::max(0.0, std::abs(q(0) - kBox.x()) - hx - kBoxSize / 2);
  const double dy = std::max(0.0, std::abs(q(1) - kBox.y()) - hy - kBoxSize / 2);
  return std::hypot(dx, dy);
}

}  // namespace

TEST_CASE("a default door trial in C++ opens the door by Table 5's criteria") {
  Simulation sim = door_scene(3);
  const DoorTrialConfig config = DoorTrialConfig::paper();
  const vamm::sim::DoorTrialResult result = vamm::sim::run_door_trial(sim, config);
  const vamm::sim::TrialLog& log = result.log;
  INFO(log.message);
  REQUIRE(vamm::ok(log.status));
  REQUIRE_FALSE(log.diverged);
  REQUIRE(result.final_phase == DoorPhase::Done);
  REQUIRE(result.phase.size() == log.size());
  CHECK(log.time.back() < config.duration_limit);

  // Phases A to E in order, each for at least one cycle.
  for (std::size_t k = 1; k < result.phase.size(); ++k) REQUIRE(result.phase[k] >= result.phase[k - 1]);
  for (DoorPhase p :
       {DoorPhase::Avoid, DoorPhase::Approach, DoorPhase::Grasp, DoorPhase::Press, DoorPhase::Push})
    CHECK(std::find(result.phase.begin(), result.phase.end(), p) != result.phase.end());

  // The weld engaged and the latch let go, as the scene logged them; the hinge angle at the end read
  // from MuJoCo's own joint position is the log's last door angle, and the door opened >= 30 deg.
  CHECK(std::count(log.grasped.begin(), log.grasped.end(), 1) > 0);
  CHECK(std::count(log.latched.begin(), log.latched.end(), 0) > 0);
  const mjModel* m = sim.physics().model();
  const int hinge = m->jnt_qposadr[mj_name2id(m, mjOBJ_JOINT, "door_hinge")];
  CHECK(sim.physics().data()->qpos[hinge] == Approx(log.door_angle.back()).margin(1e-12));
  CHECK(result.max_door_angle() >= 30.0 * kDegree);

  // No base-obstacle contact: the chassis footprint stays clear of the true box at every cycle.
  double least = 1e9;
  for (const auto& q : log.q) least = std::min(least, chassis_to_box(q, sim));
  CHECK(least > 0.0);
  CHECK(result.min_clearance() == Approx(least).margin(0.02));

  // With the handle seen exactly, B ends with the reference on the true door's grasp point (the plan's
  // door is 3 cm and 2 cm off), where the grasp engaged.
  const vamm::Door<double> true_door;
  const auto last_b =
      std::find(result.phase.begin(), result.phase.end(), DoorPhase::Grasp) - result.phase.begin() - 1;
  REQUIRE(last_b > 0);
  const Eigen::Vector3d reference = log.reference_pose[std::size_t(last_b)].head<3>();
  CHECK((reference - true_door.grasp_position(0.0, 0.0)).norm() < 1e-6);
  CHECK_FALSE(result.grasp_slipped);  // the weld's 10 N stay far below the grip's 235 N
  CHECK(result.success());
}

TEST_CASE("a grip that slips fails the door trial: the weld lets go and Table 5's success is lost") {
  Simulation sim = door_scene(3);
  // A grip holding 3 N against the default trial's push (the weld carries 9-10 N through D-E) slips.
  sim.set_grip_holding_force(3.0);
  DoorTrialConfig config = DoorTrialConfig::paper();
  config.duration_limit = 30.0;  // past the default trial's end (28.7 s), short of the full limit
  const vamm::sim::DoorTrialResult result = vamm::sim::run_door_trial(sim, config);
  const vamm::sim::TrialLog& log = result.log;
  CHECK(result.grasped);
  CHECK(result.grasp_slipped);
  CHECK(sim.grasp_slipped());
  // The scene's weld engaged, then let go and stayed open.
  const auto engaged = std::find(log.grasped.begin(), log.grasped.end(), 1);
  REQUIRE(engaged != log.grasped.end());
  const auto lost = std::find(engaged, log.grasped.end(), 0);
  REQUIRE(lost != log.grasped.end());
  CHECK(std::count(lost, log.grasped.end(), 1) == 0);
  CHECK_FALSE(result.success());
}

TEST_CASE("a door trial refuses a bad configuration, naming the field") {
  Simulation sim = door_scene(1);
  const auto refused = [&sim](DoorTrialConfig config, const std::string& field) {
    INFO(field);
    REQUIRE_THROWS_AS(vamm::sim::run_door_trial(sim, config), vamm::Error);
    REQUIRE_THROWS_WITH(vamm::sim::run_door_trial(sim, config), Catch::Contains(field));
  };
  DoorTrialConfig config = DoorTrialConfig::paper();
  config.duration_limit = -1.0;
  refused(config, "duration_limit = -1");
  config = DoorTrialConfig::paper();
  config.tare_duration = std::nan("");
  refused(config, "tare_duration");
  config = DoorTrialConfig::paper();
  config.mapped_obstacles[0].half_extents.x() = 0.0;
  refused(config, "mapped_obstacles");
  config = DoorTrialConfig::paper();
  config.perception_offset.y() = INFINITY;
  refused(config, "perception_offset");
  config = DoorTrialConfig::paper();
  config.later_perception_offsets = {Eigen::Vector3d(0.0, std::nan(""), 0.0)};
  refused(config, "later_perception_offsets");
  config = DoorTrialConfig::paper();
  config.sequencer.grasp_attempts = 0;
  refused(config, "grasp_attempts = 0");
  config = DoorTrialConfig::paper();
  config.ee_tracking_gain = 0.0;
  refused(config, "ee_tracking_gain = 0");
  config = DoorTrialConfig::paper();
  config.sequencer.grasp_timeout = 0.5;  // shorter than the gripper's closing time
  refused(config, "grasp_timeout = 0.5");
  config = DoorTrialConfig::paper();
  config.planned_door.lever_axis_distance = 2.0;  // beyond the panel
  refused(config, "lever_axis_distance = 2");
  config = DoorTrialConfig::paper();
  config.success_door_angle = 0.0;
  refused(config, "success_door_angle");
  config = DoorTrialConfig::paper();
  config.joint_limits.deceleration = -1.0;
  refused(config, "joint_limits.deceleration = -1");
  config = DoorTrialConfig::paper();
  config.limit_handling = static_cast<vamm::LimitHandling>(7);
  refused(config, "limit_handling = 7");
  // Joint 6's stops are 4.46 rad apart: two 3 rad margins leave no room, which the controller refuses.
  config = DoorTrialConfig::paper();
  config.joint_limits = {2.0, 3.0};
  refused(config, "joint_limits.margin = 3");
  // A box mapped on the robot's start: no base path, named as the map's fault.
  config = DoorTrialConfig::paper();
  config.mapped_obstacles[0].center = Eigen::Vector2d::Zero();
  refused(config, "mapped_obstacles");
}

TEST_CASE("a door trial whose first sight of the handle is 2 cm off misses, looks again and opens the door") {
  // 2 cm along the panel: twice the gripper's capture distance (the scene's vamm_grasp_tolerance), so the
  // first closing cannot engage; the second sight, from the pre-grasp pose, is exact.
  DoorTrialConfig config = DoorTrialConfig::paper();
  const Eigen::Vector3d exact = config.perception_offset;
  config.perception_offset += 0.02 * vamm::Door<double>().panel_direction(0.0);
  config.later_perception_offsets = {exact};
  Simulation sim = door_scene(3);
  const vamm::sim::DoorTrialResult result = vamm::sim::run_door_trial(sim, config);
  const vamm::sim::TrialLog& log = result.log;
  INFO(log.message);
  REQUIRE(vamm::ok(log.status));
  // Phase order A B C B C D E: the re-approach after the miss, then the task as usual.
  std::vector<DoorPhase> order;
  for (DoorPhase p : result.phase)
    if (order.empty() || order.back() != p) order.push_back(p);
  CHECK(order == std::vector<DoorPhase>{DoorPhase::Avoid, DoorPhase::Approach, DoorPhase::Grasp,
                                        DoorPhase::Approach, DoorPhase::Grasp, DoorPhase::Press,
                                        DoorPhase::Push});
  CHECK(result.final_phase == DoorPhase::Done);
  // The weld engaged only in the second C, and the task then meets Table 5's criteria.
  const auto second_b = std::find(std::find(result.phase.begin(), result.phase.end(), DoorPhase::Grasp),
                                  result.phase.end(), DoorPhase::Approach) -
                        result.phase.begin();
  const auto engaged = std::find(log.grasped.begin(), log.grasped.end(), 1) - log.grasped.begin();
  CHECK(engaged > second_b);
  CHECK(result.grasp_attempts == 2);
  CHECK(result.max_door_angle() >= 30.0 * kDegree);
  CHECK(result.success());

  // With one closing (the paper's single attempt) the same miss aborts the task in C, never grasped.
  config.sequencer.grasp_attempts = 1;
  const vamm::sim::DoorTrialResult single = vamm::sim::run_door_trial(sim, config);
  CHECK(single.final_phase == DoorPhase::Aborted);
  CHECK(std::count(single.log.grasped.begin(), single.log.grasped.end(), 1) == 0);
  CHECK_FALSE(single.success());
}

TEST_CASE("tared at the start, the estimate reads the free tool's zero wrench through phase A") {
  // The first 8 s of the trial: phase A, the base driving around the box and nothing touching the tool,
  // so the true wrench (the scene's) is zero and the estimate's torque is all error. Untared, the
  // sensors' offsets read as a torque that the orientation admittance follows; the start tare (the mean
  // residual of the first tare_duration) removes them at every pose, leaving the noise and the errors
  // that vary with the pose (the sensitivity and the robot model's).
  const auto torque_error_in_a = [](bool tare_at_start) {
    Simulation sim = door_scene(3);
    DoorTrialConfig config = DoorTrialConfig::paper();
    config.tare_at_start = tare_at_start;
    config.duration_limit = 8.0;
    const vamm::sim::DoorTrialResult result = vamm::sim::run_door_trial(sim, config);
    const vamm::sim::TrialLog& log = result.log;
    double squares = 0.0, largest_true = 0.0;
    int rows = 0;
    for (std::size_t k = 0; k < log.size(); ++k) {
      if (log.time[k] < 2.0 * config.tare_duration || result.phase[k] != DoorPhase::Avoid) continue;
      largest_true = std::max(largest_true, log.true_wrench[k].norm());
      squares += (log.estimated_wrench[k] - log.true_wrench[k]).tail<3>().squaredNorm();
      ++rows;
    }
    REQUIRE(rows > 5000);  // A lasts longer than the 8 s run here (about 11-13 s)
    CHECK(largest_true == 0.0);
    return std::sqrt(squares / rows);
  };
  const double untared = torque_error_in_a(false);
  const double tared = torque_error_in_a(true);
  CAPTURE(untared, tared);
  // Measured: 0.19 N m RMS untared, 0.06 tared (Table 3's tared estimate: up to 0.063 N m RMS).
  CHECK(tared < 0.5 * untared);
  CHECK(tared < 0.1);
}

// The stops as hard bounds change nothing while the joints stay far from them: the bound towards a stop
// whose margin is d away, sqrt(2 a d), then exceeds every joint's speed limit, so the resolution gets the
// speed limits it had without them. The log's own joint angles against the Gen3's stops show that this
// trial stays there, and the commands are then the same to the bit, with either handling of the bounds.
TEST_CASE("with the Gen3's stops on, a door trial far from them commands what it does without them") {
  Simulation sim = door_scene(3);
  DoorTrialConfig config = DoorTrialConfig::paper();
  REQUIRE(config.joint_limits.enabled());  // the experiment's a = 2 rad/s^2, 0.1 rad margin
  const double deceleration = config.joint_limits.deceleration, margin = config.joint_limits.margin;
  config.joint_limits = {};
  const vamm::sim::DoorTrialResult free_run = vamm::sim::run_door_trial(sim, config);
  REQUIRE(free_run.success());

  config.joint_limits = {deceleration, margin};
  const vamm::Chain<double, 7> arm = vamm::gen3_chain<double>(sim.geometry().tool_length);
  double least_bound = INFINITY;  // sqrt(2 a d) over the log, d the distance to the nearer margin
  for (const auto& q : free_run.log.q)
    for (int j = 0; j < 7; ++j) {
      const double to_stop = std::min(q(3 + j) - arm.lower_limits()(j), arm.upper_limits()(j) - q(3 + j));
      least_bound = std::min(least_bound, std::sqrt(2.0 * deceleration * (to_stop - margin)));
    }
  CHECK(least_bound > arm.velocity_limits().maxCoeff());

  using vamm::LimitHandling;
  for (LimitHandling handling : {LimitHandling::Scale, LimitHandling::SaturateInNullSpace}) {
    config.limit_handling = handling;
    Simulation same_draws = door_scene(3);  // a scene's noise runs on across trials: a new one
    const vamm::sim::DoorTrialResult bounded = vamm::sim::run_door_trial(same_draws, config);
    REQUIRE(bounded.log.size() == free_run.log.size());
    for (std::size_t k = 0; k < bounded.log.size(); ++k)
      REQUIRE(bounded.log.command[k] == free_run.log.command[k]);
    CHECK(bounded.max_door_angle() == free_run.max_door_angle());
  }
}
