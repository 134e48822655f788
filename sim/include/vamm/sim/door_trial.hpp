#pragma once
// One door-opening trial of Sec. 4.3 (Figs. 13-15, Table 5) run entirely in C++: the library's
// DoorSequencer plans phases A-E (avoid, approach, grasp, press, push) and the base path around the
// mapped box from the *estimated* door, and the controller (eq. 9-11 and eq. 6, base rows x, y, theta)
// tracks both references in the harness's door scene on the joint-torque wrench estimate.
//
// What the robot knows (DoorTrialConfig): the planned door (the estimate: its hinge radius and handle
// height wrong), the map of the box (its ranging error), and the handle as it sees it before grasping:
// during B the EE reference is carried by a minimum-jerk blend to the observed bar (perception_offset
// = observed bar - planned grasp point), and the press and swing arcs keep the plan's geometry carried
// with it, so their radius error stays and the admittance absorbs it. After a missed grasp (the
// sequencer's re-approach) the robot looks at the handle again from the pre-grasp pose: the reference
// moves from the last sight to the next (later_perception_offsets) by minimum jerk over the rest there.
// The wrench estimate is tared in joint space over the last tare_duration at rest at the pre-grasp pose,
// before anything touches the tool: the mean residual tau_model - tau_sensor becomes the estimator's
// torque offset (Simulation::set_torque_offset), which removes the sensors' offsets at every later pose.
// A wrench subtracted at that pose would not: the pseudo-inverse maps the same joint offsets to a
// different wrench elsewhere, and the orientation admittance turns the tool by the difference. With
// tare_at_start the robot also zeroes its torque sensing over the trial's first tare_duration, at its
// start pose, as a robot does before it moves: A and B's approach then run without the sensors' offsets,
// which the orientation admittance would follow on the way to the handle (tenths of a newton-metre at the
// tool as the arm reaches for it), and the arm's self-motion would carry it elsewhere. The pre-grasp tare
// replaces it. With replan_swing the robot re-plans the swing online in E about the hinge fitted to
// the lever axis point its held tool implies (SwingReplanner), from the tool pose less the sight's offset
// (the plan's frame).
//
// DoorTrialReference is the reference function of the runner (run_trial's reference(t, sim)); it reads
// the events (grasp engaged, latch released) from the scene. run_door_trial runs the runner's own cycle
// (detail::close_loop_cycle) and adds what run_trial has no hook for: the end of the trial on the
// sequencer's event (Done or Aborted) instead of a fixed duration. Python's vamm.experiments.door.trial()
// is the same logic through the bindings; tests/python/test_door_trial.py runs both on one layout.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "vamm/base_path.hpp"
#include "vamm/controller.hpp"
#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/door.hpp"
#include "vamm/door_sequencer.hpp"
#include "vamm/error.hpp"
#include "vamm/gains.hpp"
#include "vamm/gen3.hpp"
#include "vamm/joint_limits.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/redundancy.hpp"
#include "vamm/sim/runner.hpp"
#include "vamm/sim/scene.hpp"
#include "vamm/sim/simulation.hpp"
#include "vamm/swing_replanner.hpp"

namespace vamm::sim {

enum class DoorTrialLaw { Fixed, Variable, Tank };

// The sequencer's obstacle capacity, the same as the Python DoorSequencer's.
constexpr int kDoorTrialObstacles = 16;

struct DoorTrialConfig {
  DoorParameters<double> planned_door;                          // the door as estimated
  Eigen::Vector3d perception_offset = Eigen::Vector3d::Zero();  // observed bar - planned grasp point [m]
  // The handle as seen again before grasp attempts 2, 3, ... (same convention); past the list's end the
  // last sight stands.
  std::vector<Eigen::Vector3d> later_perception_offsets;
  std::vector<GroundBox<double>> mapped_obstacles;  // the robot's map of the boxes
  DoorSequencerParameters<double> sequencer;
  DoorTrialLaw law = DoorTrialLaw::Variable;
  double ee_tracking_gain = 40.0;      // K_e of eq. 9 (Sec. 4.2)
  double base_tracking_gain = 20.0;    // K_b
  ArmConditioning<double> arm_conditioning;  // beyond the paper: off (gain 0) by default
  // Beyond the paper: the Gen3's stops as hard velocity bounds (joint_limits.hpp), off by default (on in
  // paper()), and how the resolution keeps the command within its bounds (redundancy.hpp).
  JointPositionLimits<double> joint_limits;
  LimitHandling limit_handling = LimitHandling::Scale;
  double wheel_rim_speed_limit = 1.1;  // m/s, a Ridgeback-class platform's top speed
  // The base stops where the EE keeps its initial planar offset from the base at the grasp, shifted this
  // far toward the hinge side of the handle (m) so that the forearm keeps clear of the latch-side jamb.
  double base_hinge_offset = 0.0;
  // true: the gripper closes in C, at rest at the end of the insertion (Fig. 13a); false: the grasp
  // engages as soon as the tool comes within its capture tolerance (the harness's auto grasp).
  bool grasp_in_phase_c = false;
  double tare_duration = 0.15;                     // s at rest at the pre-grasp pose (and at the start)
  bool tare_at_start = true;                       // also tare over the trial's first tare_duration
  double duration_limit = 45.0;                    // s; not finished by then counts as failed
  double success_door_angle = 0.5235987755982988;  // 30 deg
  bool replan_swing = false;                       // re-plan E's swing about the fitted hinge
  SwingReplannerConfig<double> replan;             // its fit and blend
  Coordinates start = Simulation::paper_q0();

  // The door experiment's defaults (bindings/python/vamm/experiments/config.py, section door):
  // hinge radius 3 cm too long and handle 2 cm too low in the plan, a 40 deg swing asked for, the base
  // taking 0.7 of the grasp point's swing and stopping 0.175 m toward the hinge, the lever let go once
  // the latch has (sequencer.lever_release, beyond the paper), the gripper closing in C, the box of
  // scenario 1 mapped at its nominal place (0.7, -0.35), 0.3 m square, the handle seen exactly; and, from
  // section common, the Gen3's stops kept at 2 rad/s^2 with a 0.1 rad margin.
  // Its scene is door_trial_scene({0.7, -0.35}): SceneSpec::door_opening()'s own box (x 0.95) is in the
  // base's path.
  static DoorTrialConfig paper() {
    DoorTrialConfig config;
    const DoorParameters<double> true_door;
    config.planned_door.lever_axis_distance += 0.03;
    config.planned_door.lever_height -= 0.02;
    config.sequencer.trajectory.swing_angle = 40.0 * 3.14159265358979323846 / 180.0;
    config.sequencer.base_follow_fraction = 0.7;
    config.sequencer.lever_release.enabled = true;
    config.base_hinge_offset = 0.175;
    config.grasp_in_phase_c = true;
    config.joint_limits = {2.0, 0.1};
    config.mapped_obstacles.push_back(
        GroundBox<double>{Eigen::Vector2d(0.7, -0.35), Eigen::Vector2d::Constant(0.15)});
    config.perception_offset = Door<double>(true_door).grasp_position(0.0, 0.0) -
                               Door<double>(config.planned_door).grasp_position(0.0, 0.0);
    return config;
  }

  Validation validate() const noexcept {
    const Validation door = planned_door.validate();
    if (!door.valid()) return door;
    const Validation own_sequencer = sequencer.validate();
    if (!own_sequencer.valid()) return own_sequencer;
    if (!perception_offset.allFinite())
      return Validation::failure("perception_offset", 0.0, "must be finite");
    for (std::size_t i = 0; i < later_perception_offsets.size(); ++i)
      if (!later_perception_offsets[i].allFinite())
        return Validation::failure("later_perception_offsets", double(i),
                                   "entry (index given) must be finite");
    if (mapped_obstacles.size() > std::size_t(kDoorTrialObstacles))
      return Validation::failure("mapped_obstacles", double(mapped_obstacles.size()), "at most 16 boxes");
    for (std::size_t i = 0; i < mapped_obstacles.size(); ++i)
      if (!mapped_obstacles[i].is_valid())
        return Validation::failure("mapped_obstacles", double(i),
                                   "box (index given) needs a finite centre and half extents > 0");
    if (!vamm::detail::finite_positive(ee_tracking_gain))
      return Validation::failure("ee_tracking_gain", ee_tracking_gain, "must be finite and > 0");
    if (!vamm::detail::finite_positive(base_tracking_gain))
      return Validation::failure("base_tracking_gain", base_tracking_gain, "must be finite and > 0");
    if (!vamm::detail::finite_positive(wheel_rim_speed_limit))
      return Validation::failure("wheel_rim_speed_limit", wheel_rim_speed_limit, "must be finite and > 0");
    if (!std::isfinite(base_hinge_offset))
      return Validation::failure("base_hinge_offset", base_hinge_offset, "must be finite");
    if (!(tare_duration >= 0.0) || !std::isfinite(tare_duration))
      return Validation::failure("tare_duration", tare_duration, "must be finite and >= 0");
    if (!vamm::detail::finite_positive(duration_limit))
      return Validation::failure("duration_limit", duration_limit, "must be finite and > 0");
    if (!vamm::detail::finite_positive(success_door_angle) ||
        !(success_door_angle <= planned_door.opening_limit))
      return Validation::failure("success_door_angle", success_door_angle, "must lie in (0, opening_limit]");
    if (!start.allFinite()) return Validation::failure("start", 0.0, "must be finite");
    const Validation conditioning = arm_conditioning.validate();
    if (!conditioning.valid()) return conditioning;
    // The margins against the chain's own stops are checked where the controller is built.
    const Validation limits = joint_limits.validate();
    if (!limits.valid()) return limits;
    const Validation handling = validate_limit_handling(limit_handling);
    if (!handling.valid()) return handling;
    return replan.validate();
  }
};

// The door scene with one box standing on the floor (the true box; the config holds its map).
inline SceneSpec door_trial_scene(const Eigen::Vector2d& box_center, double box_size = 0.3,
                                  double box_height = 0.25) {
  SceneSpec scene = SceneSpec::door_opening();
  scene.obstacles = {BoxObstacle{box_center.x(), box_center.y(), 0.0, box_size, box_size, box_height}};
  return scene;
}

namespace detail {

// The door trial's configuration errors: "door trial: <field> = <value>: <reason>".
inline void require_door_trial(const Validation& v) {
  if (v.valid()) return;
  char value[32];
  std::snprintf(value, sizeof value, "%g", v.value);
  throw Error(std::string("door trial: ") + v.field + " = " + value + ": " + v.reason);
}

// The unit quaternion of a rotation with w >= 0 (the sign the Python trial plans from).
inline Eigen::Quaterniond positive_quaternion(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

// The paper's presets of each gain law, as the Python experiments take them (Table 2, eq. 13-17).
inline AdmittanceGains<double> paper_law_parameters(const FixedGains<double>*) {
  return paper_nominal_gains<double>();
}
inline VariableParameters<double> paper_law_parameters(const VariableGains<double>*) {
  return paper_variable_parameters<double>();
}
inline EnergyTankParameters<double> paper_law_parameters(const EnergyTankGains<double>*) {
  return paper_tank_parameters<double>();
}

}  // namespace detail

// The references of one door trial, one call per control cycle, as run_trial's reference(t, sim).
class DoorTrialReference {
 public:
  using Sequencer = DoorSequencer<double, kDoorTrialObstacles>;

  // Plans from the EE pose and base pose [x, y, theta] at the start; throws vamm::Error on a bad
  // configuration or a plan that fails (a box blocking the start or the goal, no path).
  DoorTrialReference(const DoorTrialConfig& config, const Pose<double>& ee_start, const Vector3& base_start,
                     double control_period)
      : config_(config),
        sequencer_(Door<double>(config.planned_door), config.sequencer),
        replanner_(Door<double>(config.planned_door), config.replan),
        dt_(control_period),
        tare_samples_(static_cast<int>(std::lround(config.tare_duration / control_period))) {
    detail::require_door_trial(config.validate());
    if (!vamm::detail::finite_positive(control_period))
      detail::require_door_trial(
          Validation::failure("control_period", control_period, "must be finite and > 0"));
    for (const GroundBox<double>& box : config.mapped_obstacles) sequencer_.add_obstacle(box);
    const Door<double>& door = sequencer_.door();
    const Eigen::Vector2d reach = ee_start.position.head<2>() - base_start.head<2>();
    const Eigen::Vector2d toward_hinge = -door.panel_direction(0.0).head<2>();
    const Eigen::Vector2d goal =
        door.grasp_position(0.0, 0.0).head<2>() - reach + config.base_hinge_offset * toward_hinge;
    const PlanStatus planned = sequencer_.plan(ee_start, base_start, goal);
    if (planned != PlanStatus::Ok)
      throw Error(std::string("door trial: mapped_obstacles: the base path cannot be planned (") +
                  to_string(planned) + ")");
  }

  // The gripper (if it closes in C) -> events from the scene -> the sequencer's next cycle -> the EE
  // reference carried to the observed bar and the base reference; then the tare sample of this cycle.
  TrialReference operator()(double /*t*/, Simulation& sim) {
    if (config_.grasp_in_phase_c && sequencer_.phase() == DoorPhase::Grasp && !sim.grasped()) sim.try_grasp();
    grasped_ = grasped_ || sim.grasped();
    released_ = released_ || !sim.latched();
    DoorEvents events;
    events.grasp_engaged = sim.grasped();
    events.latch_released = !sim.latched();
    status_ = sequencer_.update(events, dt_);
    if (ok(status_) && config_.replan_swing) {
      const Pose<double> tool = sim.tool_pose();
      const Pose<double> in_plan{tool.position - perception_offset(sequencer_.grasp_attempt()),
                                 tool.orientation};
      status_ = replanner_.update(sequencer_, in_plan);
    }
    if (sequencer_.phase() == DoorPhase::Approach && !approach_started_) {
      approach_started_ = true;
      approach_start_ = sequencer_.time();
    }
    sample_tare(sim);
    return reference();
  }

  Status status() const noexcept { return status_; }
  DoorPhase phase() const noexcept { return sequencer_.phase(); }
  bool finished() const noexcept { return sequencer_.finished(); }
  bool grasp_seen() const noexcept { return grasped_; }
  bool latch_release_seen() const noexcept { return released_; }
  const ArmVector& torque_offset() const noexcept { return offset_; }
  const Sequencer& sequencer() const noexcept { return sequencer_; }
  const SwingReplanner<double>& replanner() const noexcept { return replanner_; }

 private:
  // The sight of the handle before grasp attempt a (1, 2, ...).
  const Eigen::Vector3d& perception_offset(int attempt) const {
    const std::vector<Eigen::Vector3d>& later = config_.later_perception_offsets;
    if (attempt <= 1 || later.empty()) return config_.perception_offset;
    return later[std::min<std::size_t>(std::size_t(attempt - 2), later.size() - 1)];
  }

  // The perception blend s(t) over all of B (move and insertion): 0 -> 1 by minimum jerk from B's
  // first cycle, then held, so C-E are the plan moved by the whole offset. After a miss, the blend from
  // the last sight to the new one over the re-approach's rest at the pre-grasp pose.
  TrialReference reference() const {
    vamm::detail::MinimumJerk<double> blend;
    Eigen::Vector3d from = Eigen::Vector3d::Zero();
    const int attempt = sequencer_.grasp_attempt();
    if (attempt > 1) {
      blend = vamm::detail::minimum_jerk(sequencer_.time() - sequencer_.reobserve_start(),
                                         config_.sequencer.reobserve_duration);
      from = perception_offset(attempt - 1);
    } else if (approach_started_) {
      blend = vamm::detail::minimum_jerk(sequencer_.time() - approach_start_,
                                         sequencer_.nominal_duration(DoorPhase::Approach));
    }
    const Eigen::Vector3d change = perception_offset(attempt) - from;
    TrialReference target;
    target.ee = Pose<double>{sequencer_.ee_pose().position + from + blend.progress * change,
                             sequencer_.ee_pose().orientation};
    target.ee_twist = sequencer_.ee_twist();
    target.ee_twist.head<3>() += blend.rate * change;
    target.base = sequencer_.base_pose();
    target.base_rate = sequencer_.base_rate();
    return target;
  }

  // Each tare averages the residual over tare_samples cycles, the tool in free space, and hands it to
  // the estimator, from the next measurement on: at the start (tare_at_start), from the first cycle;
  // before B's insertion, which starts approach_move = nominal(B) - insert_duration after B's start,
  // over the cycles before it, the tool at rest at the pre-grasp pose.
  void sample_tare(Simulation& sim) {
    const ArmVector& residual = sim.measurement().torque_residual;
    if (config_.tare_at_start && start_tare_.add(residual, tare_samples_)) set_offset(sim, start_tare_);
    if (!approach_started_) return;
    const double insertion = approach_start_ + sequencer_.nominal_duration(DoorPhase::Approach) -
                             config_.sequencer.trajectory.insert_duration;
    if (sequencer_.time() < insertion - config_.tare_duration) return;
    if (pre_grasp_tare_.add(residual, tare_samples_)) set_offset(sim, pre_grasp_tare_);
  }

  // The mean of a tare's residuals, one per cycle.
  struct Tare {
    int collected = 0;
    ArmVector sum = ArmVector::Zero();
    // Adds a residual while the tare is short of samples; true when this one completes it.
    bool add(const ArmVector& residual, int samples) {
      if (collected >= samples) return false;
      sum += residual;
      return ++collected == samples;
    }
  };

  void set_offset(Simulation& sim, const Tare& tare) {
    offset_ = tare.sum / double(tare.collected);
    if (!ok(sim.set_torque_offset(offset_))) status_ = Status::NonFiniteInput;
  }

  DoorTrialConfig config_;
  Sequencer sequencer_;
  SwingReplanner<double> replanner_;
  double dt_;
  int tare_samples_;
  Tare start_tare_;
  Tare pre_grasp_tare_;
  ArmVector offset_ = ArmVector::Zero();
  bool approach_started_ = false;
  double approach_start_ = 0.0;
  bool grasped_ = false;
  bool released_ = false;
  Status status_ = Status::Ok;
};

// The log of run_trial (a row per cycle, after its physics step) and the door's own outcome.
struct DoorTrialResult {
  TrialLog log;
  std::vector<DoorPhase> phase;                 // the sequencer's phase at each row
  std::vector<std::uint8_t> lever_settled;      // its lever_settled() at each row (1: settled)
  std::vector<Eigen::Vector2d> planned_path;    // the base path's waypoints
  ArmVector torque_offset = ArmVector::Zero();  // the joint-space tare the trial set
  bool grasped = false;
  bool grasp_slipped = false;  // the grip let go under a force above its holding force (Simulation)
  bool latch_released = false;
  int grasp_attempts = 0;  // closings of the gripper begun (1 without a miss)
  DoorPhase final_phase = DoorPhase::Idle;
  double success_door_angle = 0.0;
  bool replanned = false;  // the swing was re-planned (replan_swing)
  double replan_door_angle = std::numeric_limits<double>::quiet_NaN();  // the door reference then [rad]

  double duration() const { return log.time.empty() ? 0.0 : log.time.back() - log.time.front(); }
  double max_door_angle() const {
    double angle = 0.0;
    for (double a : log.door_angle) angle = a > angle ? a : angle;
    return angle;
  }
  double min_clearance() const {
    double least = std::numeric_limits<double>::infinity();
    for (double c : log.clearance) least = c < least ? c : least;
    return least;
  }
  // Table 5's success: the task finished, grasp engaged (and never slipped), latch released, the door
  // opened at least success_door_angle, and the base never touched a box.
  bool success() const {
    return final_phase == DoorPhase::Done && ok(log.status) && !log.diverged && grasped && !grasp_slipped &&
           latch_released && max_door_angle() >= success_door_angle && min_clearance() > 0.0;
  }
};

// The controller's model of the scene's robot (mecanum base, Gen3 with the scene's tool, the mount of
// wmm.xml), wheels limited to the rim speed.
using DoorTrialModel = MobileManipulator<MecanumBase<double>, Chain<double, 7>>;

inline DoorTrialModel door_trial_model(const Simulation& sim, double wheel_rim_speed_limit) {
  const WmmGeometry& g = sim.geometry();
  return DoorTrialModel(
      sim.mecanum_base(), gen3_chain<double>(g.tool_length),
      mount_from_xyz_yaw(g.mount_position.x(), g.mount_position.y(), g.mount_position.z(), g.mount_yaw),
      wheel_rim_speed_limit / g.wheel_radius);
}

namespace detail {

// The runner's cycle (see run_trial) with the sequencer's end. The controller reads the encoders of the
// measurement, as the Python trial does.
template <typename Law_>
DoorTrialResult run_door_trial_with(Simulation& sim, const DoorTrialConfig& config) {
  require_door_trial(config.validate());
  sim.reset(config.start);
  sim.set_torque_offset(ArmVector::Zero());  // untared until this trial's own tare
  sim.set_auto_grasp(!config.grasp_in_phase_c);
  DoorTrialModel wmm = door_trial_model(sim, config.wheel_rim_speed_limit);
  const Coordinates q0 = sim.measurement().q;
  if (!ok(wmm.update(q0))) throw Error("door trial: start: the controller's model rejects it");
  const Pose<double> ee0{wmm.ee_pose().translation(), positive_quaternion(wmm.ee_pose().linear())};

  using Controller = vamm::Controller<DoorTrialModel, Law_, 3>;
  typename Controller::Config controller_config;
  controller_config.admittance = paper_law_parameters(static_cast<const Law_*>(nullptr));
  controller_config.ee_tracking_gain.setConstant(config.ee_tracking_gain);
  controller_config.base_tracking_gain.setConstant(config.base_tracking_gain);
  controller_config.arm_conditioning = config.arm_conditioning;
  controller_config.joint_limits = config.joint_limits;
  controller_config.limit_handling = config.limit_handling;
  Controller controller(wmm, controller_config);
  controller.reset(ee0);
  DoorTrialReference reference(config, ee0, q0.head<3>(), sim.control_period());

  DoorTrialResult result;
  result.success_door_angle = config.success_door_angle;
  for (int i = 0; i < reference.sequencer().base_path().waypoint_count(); ++i)
    result.planned_path.push_back(reference.sequencer().base_path().waypoint(i));
  TrialLog& log = result.log;
  const long cycles = std::lround(config.duration_limit / sim.control_period());
  for (long k = 0; k < cycles; ++k) {
    const double t = sim.time();
    const TrialReference target = timed_reference(reference, t, sim, log);
    if (!ok(reference.status())) {
      log.status = reference.status();
      log.message =
          std::string("door sequencer at t = ") + std::to_string(t) + " s: " + to_string(reference.status());
      break;
    }
    if (reference.finished()) break;
    const Measurement& m = sim.measurement();
    if (!close_loop_cycle(sim, controller, m.q, m.estimated_wrench, target, t, log)) break;
    result.phase.push_back(reference.phase());
    result.lever_settled.push_back(reference.sequencer().lever_settled() ? 1 : 0);
  }
  result.torque_offset = reference.torque_offset();
  result.grasped = reference.grasp_seen();
  result.grasp_slipped = sim.grasp_slipped();
  result.latch_released = reference.latch_release_seen();
  result.grasp_attempts = reference.sequencer().grasp_attempt();
  result.final_phase = reference.phase();
  result.replanned = reference.replanner().replanned();
  if (result.replanned) result.replan_door_angle = reference.replanner().replan_door_angle();
  return result;
}

}  // namespace detail

// Resets the simulation to config.start, closes the gripper as config says (in C, or auto grasp), and runs
// the door task until the sequencer ends it (Done or Aborted), the controller fails, the physics
// diverges, or duration_limit passes. Throws vamm::Error naming the field of a bad configuration.
inline DoorTrialResult run_door_trial(Simulation& sim, const DoorTrialConfig& config) {
  switch (config.law) {
    case DoorTrialLaw::Fixed:
      return detail::run_door_trial_with<FixedGains<double>>(sim, config);
    case DoorTrialLaw::Tank:
      return detail::run_door_trial_with<EnergyTankGains<double>>(sim, config);
    case DoorTrialLaw::Variable:
      return detail::run_door_trial_with<VariableGains<double>>(sim, config);
  }
  throw Error("door trial: law: not one of fixed, variable, tank");
}

}  // namespace vamm::sim
