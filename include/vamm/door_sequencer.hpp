#pragma once
// The phases of the door-opening task (Sec. 4.3, Fig. 13a): (A) the base side-steps the ground
// obstacles, (B) the robot advances to the handle, (C) the gripper closes on it, (D) the end-effector
// presses the lever, (E) the door is pushed open. Each cycle the sequencer advances its clock, moves
// from phase to phase on time or on events, and produces both references of the dual-trajectory
// controller: the end-effector pose and twist x_e^r (input of the admittance, eq. 10-11) and the base
// pose and rate x_b^d (eq. 3), at constant yaw.
//
// A ends, and B ends, on time (A is the base path up to its last leg; B is the last leg with the
// end-effector's move to the pre-grasp pose, then the insertion onto the bar). C waits for the grasp to
// engage (and for the gripper's closing time); a grasp that has not engaged by the timeout is a miss. A
// real gripper misses when the handle is not where the robot saw it (the perception error exceeds the
// jaws' capture): after a miss the end-effector backs out to the pre-grasp pose along the insertion
// reversed, rests there for reobserve_duration while the caller looks at the handle again, and inserts
// anew (phase B again, at rest at both ends), up to grasp_attempts closings before the task is Aborted.
// D presses the lever; E starts once the latch has let go (the caller's event: lever past the release
// angle, or a latch sensor) or, failing that, a timeout after the press arc has ended. E swings the
// door with the lever held down while the base follows a fraction of the grasp point's planar motion
// due to the swing (the paper's base "planned to follow the EE's motion"). Every hand-over is at rest
// except D -> E when the latch lets go early, where the lever keeps its own timing, so the reference
// velocity is continuous throughout.
//
// With lever_release enabled (beyond the paper; LeverRelease) the press stops when the latch lets go, and
// the lever turns back towards rest once the door has opened past the bolt's clearance, instead of being
// held at the throw through the whole swing.
//
// In E the swing can be re-planned about a better door (replan_swing), e.g. one re-anchored on the
// hinge fitted to the grasped handle's path (HingeEstimator, door_about_hinge): the reference is carried
// from the old arc onto the new one by a minimum-jerk blend, so that it stays continuous in pose and
// velocity, and the door angle keeps its timing.
#include <cmath>
#include <cstdint>

#include "vamm/base_path.hpp"
#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/door.hpp"
#include "vamm/door_trajectory.hpp"
#include "vamm/error.hpp"
#include "vamm/lever_release.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"
#include "vamm/status.hpp"

namespace vamm {

enum class DoorPhase : std::uint8_t { Idle, Avoid, Approach, Grasp, Press, Push, Done, Aborted };

// The paper's letters A-E; '-' before the plan, after the end or after an abort.
constexpr char phase_letter(DoorPhase phase) noexcept {
  switch (phase) {
    case DoorPhase::Avoid:
      return 'A';
    case DoorPhase::Approach:
      return 'B';
    case DoorPhase::Grasp:
      return 'C';
    case DoorPhase::Press:
      return 'D';
    case DoorPhase::Push:
      return 'E';
    default:
      return '-';
  }
}

constexpr const char* to_string(DoorPhase phase) noexcept {
  switch (phase) {
    case DoorPhase::Idle:
      return "idle";
    case DoorPhase::Avoid:
      return "avoid";
    case DoorPhase::Approach:
      return "approach";
    case DoorPhase::Grasp:
      return "grasp";
    case DoorPhase::Press:
      return "press";
    case DoorPhase::Push:
      return "push";
    case DoorPhase::Done:
      return "done";
    case DoorPhase::Aborted:
      return "aborted";
  }
  return "unknown";
}

// What the robot observed this cycle. Both are latched: once seen, they count for the rest of the task.
struct DoorEvents {
  bool grasp_engaged = false;   // the gripper holds the bar
  bool latch_released = false;  // the lever is past the latch release angle (or a latch sensor says so)
};

template <typename Scalar_>
struct DoorSequencerParameters {
  using Scalar = Scalar_;
  DoorTrajectoryParameters<Scalar> trajectory;
  BasePathParameters<Scalar> base_path;
  Scalar approach_duration = Scalar(4.0);     // least time of B's move to the pre-grasp pose [s]
  Scalar grasp_duration = Scalar(1.0);        // the gripper's closing time: C lasts at least this [s]
  Scalar grasp_timeout = Scalar(6.0);         // C without an engaged grasp by then: a miss [s]
  int grasp_attempts = 2;                     // closings of the gripper (C) before a miss aborts the task
  Scalar reobserve_duration = Scalar(1.0);    // after a miss, the rest at the pre-grasp pose [s]
  Scalar release_timeout = Scalar(2.0);       // after the press arc, E starts even without the event [s]
  Scalar base_follow_fraction = Scalar(0.5);  // share of the EE's planar motion in E that the base takes
  LeverReleaseParameters<Scalar> lever_release;  // letting the lever go in E (off: held at the throw)

  Validation validate() const noexcept {
    const Validation own_trajectory = trajectory.validate();
    if (!own_trajectory.valid()) return own_trajectory;
    const Validation own_path = base_path.validate();
    if (!own_path.valid()) return own_path;
    if (!detail::finite_positive(approach_duration))
      return Validation::failure("approach_duration", double(approach_duration), "must be finite and > 0");
    if (!(grasp_duration >= Scalar(0)) || !std::isfinite(grasp_duration))
      return Validation::failure("grasp_duration", double(grasp_duration), "must be finite and >= 0");
    if (!(grasp_timeout >= grasp_duration) || !std::isfinite(grasp_timeout))
      return Validation::failure("grasp_timeout", double(grasp_timeout),
                                 "must be finite and >= grasp_duration");
    if (!(grasp_attempts >= 1))
      return Validation::failure("grasp_attempts", double(grasp_attempts), "must be >= 1");
    if (!(reobserve_duration >= Scalar(0)) || !std::isfinite(reobserve_duration))
      return Validation::failure("reobserve_duration", double(reobserve_duration), "must be finite and >= 0");
    if (!(release_timeout >= Scalar(0)) || !std::isfinite(release_timeout))
      return Validation::failure("release_timeout", double(release_timeout), "must be finite and >= 0");
    if (!(base_follow_fraction >= Scalar(0)) || !(base_follow_fraction <= Scalar(1)))
      return Validation::failure("base_follow_fraction", double(base_follow_fraction), "must lie in [0, 1]");
    const Validation own_release = lever_release.validate();
    if (!own_release.valid()) return own_release;
    // The lever turns back once the door reference passes the clear angle: within the swing, or never.
    if (lever_release.enabled && !(lever_release.clear_door_angle < trajectory.swing_angle))
      return Validation::failure("lever_release.clear_door_angle", double(lever_release.clear_door_angle),
                                 "must be below trajectory.swing_angle");
    return Validation{};
  }
};

template <typename Scalar_, int MaxObstacles_ = 8>
class DoorSequencer {
 public:
  using Scalar = Scalar_;
  using Vector2 = vamm::Vector2<Scalar>;
  using Vector3 = vamm::Vector3<Scalar>;
  using Parameters = DoorSequencerParameters<Scalar>;
  using Path = BasePath<Scalar, MaxObstacles_>;

  // planned_door: the door as the robot believes it to be (estimated parameters); the references
  // are planned from it, and the admittance absorbs what it gets wrong.
  DoorSequencer(const Door<Scalar>& planned_door, const Parameters& parameters = Parameters())
      : parameters_(parameters),
        trajectory_(planned_door, parameters.trajectory),
        swing_(trajectory_),
        replanned_(trajectory_),
        path_(parameters.base_path),
        lever_release_(parameters.lever_release) {
    validation_ = validate();
    require(validation_);
  }

  Validation validate() const noexcept {
    const Validation own = parameters_.validate();
    if (!own.valid()) return own;
    return trajectory_.validate();
  }
  bool valid() const noexcept { return validation_.valid(); }

  PlanStatus add_obstacle(const GroundBox<Scalar>& box) noexcept { return path_.add_obstacle(box); }
  void clear_obstacles() noexcept { path_.clear_obstacles(); }

  // Plans the task from the present end-effector pose and base pose q_b = [x, y, theta]; the base
  // stops where the end-effector keeps, at the grasp, the planar offset from the base it has now.
  template <typename BaseDerived>
  PlanStatus plan(const Pose<Scalar>& ee_start, const Eigen::MatrixBase<BaseDerived>& base_start) noexcept {
    if (!ee_start.is_finite() || !base_start.allFinite()) return PlanStatus::NonFiniteInput;
    const Vector2 reach = ee_start.position.template head<2>() - base_start.template head<2>();
    const Vector2 goal = trajectory_.grasp_pose().position.template head<2>() - reach;
    return plan(ee_start, base_start, goal);
  }

  // As above with the base's stopping point (world x, y) given.
  template <typename BaseDerived, typename GoalDerived>
  PlanStatus plan(const Pose<Scalar>& ee_start, const Eigen::MatrixBase<BaseDerived>& base_start,
                  const Eigen::MatrixBase<GoalDerived>& base_goal) noexcept {
    if (!valid()) return PlanStatus::InvalidConfiguration;
    if (!ee_start.is_finite() || !base_start.allFinite() || !base_goal.allFinite())
      return PlanStatus::NonFiniteInput;
    const PlanStatus planned = path_.plan(base_start.template head<2>(), base_goal, base_start(2));
    if (planned != PlanStatus::Ok) return planned;
    ee_start_ = Pose<Scalar>{ee_start.position, ee_start.orientation.normalized()};
    base_start_ = base_start;
    const int legs = path_.segment_count();
    avoid_end_ = legs >= 2 ? path_.segment_start_time(legs - 1) : Scalar(0);
    const Scalar last_leg = legs >= 1 ? path_.segment_duration(legs - 1) : Scalar(0);
    approach_move_ = last_leg > parameters_.approach_duration ? last_leg : parameters_.approach_duration;
    approach_end_ = avoid_end_ + approach_move_ + parameters_.trajectory.insert_duration;
    time_ = Scalar(0);
    grasp_seen_ = false;
    latch_seen_ = false;
    grasp_attempt_ = 1;
    reobserve_start_ = Scalar(0);
    swing_ = trajectory_;
    replanning_ = false;
    lever_release_.reset();
    enter(avoid_end_ > Scalar(0) ? DoorPhase::Avoid : DoorPhase::Approach, Scalar(0));
    compute_references();
    return PlanStatus::Ok;
  }

  // One control cycle: advance by dt, take the events, hand over phases, update both references.
  // Without a plan, or on a bad dt, the rates are zero and nothing else changes.
  Status update(const DoorEvents& events, Scalar dt) noexcept {
    if (!valid() || phase_ == DoorPhase::Idle) return hold(Status::InvalidConfiguration);
    if (!(dt > Scalar(0)) || !std::isfinite(dt)) return hold(Status::InvalidTimeStep);
    time_ += dt;
    if (phase_ >= DoorPhase::Approach) grasp_seen_ = grasp_seen_ || events.grasp_engaged;
    if (phase_ >= DoorPhase::Press) latch_seen_ = latch_seen_ || events.latch_released;
    advance_phase();
    compute_references();
    return Status::Ok;
  }

  // E only: from now on the swing follows door (its arc for the same lever and door angles), reached
  // from the present arc by a minimum-jerk blend over blend_duration. WrongPhase outside E, Busy while
  // the previous re-plan still blends in; nothing changes then, nor on a bad door or duration.
  PlanStatus replan_swing(const Door<Scalar>& door, Scalar blend_duration) noexcept {
    if (!valid()) return PlanStatus::InvalidConfiguration;
    if (!std::isfinite(blend_duration)) return PlanStatus::NonFiniteInput;
    if (!(blend_duration > Scalar(0)) ||
        !DoorTrajectory<Scalar>::validate(door, parameters_.trajectory).valid())
      return PlanStatus::InvalidConfiguration;
    if (phase_ != DoorPhase::Push) return PlanStatus::WrongPhase;
    if (replanning_) return PlanStatus::Busy;
    replanned_ = DoorTrajectory<Scalar>(door, parameters_.trajectory);
    replan_start_ = time_;
    replan_duration_ = blend_duration;
    replanning_ = true;
    return PlanStatus::Ok;
  }
  // Whether a re-plan is blending in, and the door the swing is (or, blending, will be) planned about.
  bool replanning() const noexcept { return replanning_; }
  const Door<Scalar>& swing_door() const noexcept { return replanning_ ? replanned_.door() : swing_.door(); }

  DoorPhase phase() const noexcept { return phase_; }
  Scalar time() const noexcept { return time_; }
  Scalar phase_time() const noexcept { return time_ - phase_start_; }
  bool finished() const noexcept { return phase_ == DoorPhase::Done || phase_ == DoorPhase::Aborted; }
  // The grasp attempt under way (1 until the first miss), and whether B is a re-approach after a miss.
  int grasp_attempt() const noexcept { return grasp_attempt_; }
  // (The first B never comes back, so after a miss every B is a re-approach.)
  bool retrying() const noexcept { return phase_ == DoorPhase::Approach && grasp_attempt_ > 1; }
  // When the latest re-approach's rest at the pre-grasp pose began (0 before any miss): the caller
  // blends its new sight of the handle into the reference over [reobserve_start, + reobserve_duration].
  Scalar reobserve_start() const noexcept { return reobserve_start_; }

  const Pose<Scalar>& ee_pose() const noexcept { return ee_pose_; }
  const Twist<Scalar>& ee_twist() const noexcept { return ee_twist_; }
  const Vector3& base_pose() const noexcept { return base_pose_; }  // [x, y, theta]
  const Vector3& base_rate() const noexcept { return base_rate_; }  // [x', y', theta'] (theta' = 0)
  // The planned lever and door angles behind the present reference (zero before D).
  Scalar lever_reference() const noexcept { return lever_reference_; }
  Scalar door_reference() const noexcept { return door_reference_; }
  // Whether the lever reference stands still for the rest of the task: the press at its throw with the
  // lever held, or the release's return over (lever_release). False before D and while the lever turns.
  bool lever_settled() const noexcept {
    if (phase_ < DoorPhase::Press) return false;
    if (lever_release_.begun()) return lever_release_.returned(time_);
    if (parameters_.lever_release.enabled) return false;  // D: pressing until the latch lets go
    return time_ - press_start_ >= parameters_.trajectory.press_duration;
  }

  // The planned length of a phase; for the event-driven C, D and E the length when events come on time.
  Scalar nominal_duration(DoorPhase phase) const noexcept {
    switch (phase) {
      case DoorPhase::Avoid:
        return avoid_end_;
      case DoorPhase::Approach:
        return approach_end_ - avoid_end_;
      case DoorPhase::Grasp:
        return parameters_.grasp_duration;
      case DoorPhase::Press:
        return parameters_.trajectory.press_duration;
      case DoorPhase::Push:
        return parameters_.trajectory.swing_duration;
      default:
        return Scalar(0);
    }
  }

  Vector2 base_goal() const noexcept {
    return path_.planned() ? path_.waypoint(path_.waypoint_count() - 1) : base_start_.template head<2>();
  }
  const Path& base_path() const noexcept { return path_; }
  const DoorTrajectory<Scalar>& trajectory() const noexcept { return trajectory_; }
  const Door<Scalar>& door() const noexcept { return trajectory_.door(); }
  const Parameters& parameters() const noexcept { return parameters_; }

 private:
  Status hold(Status status) noexcept {
    ee_twist_.setZero();
    base_rate_.setZero();
    return status;
  }

  void enter(DoorPhase phase, Scalar start) noexcept {
    phase_ = phase;
    phase_start_ = start;
  }

  // Time-driven hand-overs start at their planned instant, event-driven ones at the cycle that sees
  // the event (so that their motion starts from rest at the pose the previous phase holds).
  void advance_phase() noexcept {
    if (phase_ == DoorPhase::Avoid && time_ >= avoid_end_) enter(DoorPhase::Approach, avoid_end_);
    if (phase_ == DoorPhase::Approach && time_ >= approach_end()) enter(DoorPhase::Grasp, approach_end());
    if (phase_ == DoorPhase::Grasp) {
      if (grasp_seen_ && phase_time() >= parameters_.grasp_duration) {
        enter(DoorPhase::Press, time_);
        press_start_ = time_;
      } else if (phase_time() >= parameters_.grasp_timeout) {
        if (grasp_attempt_ >= parameters_.grasp_attempts) {
          enter(DoorPhase::Aborted, time_);
          return;
        }
        ++grasp_attempt_;
        enter(DoorPhase::Approach, time_);
        reobserve_start_ = time_ + parameters_.trajectory.insert_duration;
        return;
      }
    }
    const Scalar press_elapsed = time_ - press_start_;
    const Scalar press_duration = parameters_.trajectory.press_duration;
    if (phase_ == DoorPhase::Press &&
        (latch_seen_ || press_elapsed >= press_duration + parameters_.release_timeout)) {
      enter(DoorPhase::Push, time_);
      swing_start_ = time_;
      // The sequencer's clock and the press's profile are finite (update() refuses a non-finite dt).
      if (parameters_.lever_release.enabled)
        (void)lever_release_.begin(time_, swing_.lever_profile(press_elapsed));
    }
    // Done once the swing and the press are over and, with the lever let go, its return too: the task
    // ends on a lever reference at rest.
    const bool lever_back = !lever_release_.begun() || lever_release_.returned(time_);
    if (phase_ == DoorPhase::Push && time_ - swing_start_ >= parameters_.trajectory.swing_duration &&
        press_elapsed >= press_duration && lever_back)
      enter(DoorPhase::Done, time_);
  }

  void compute_references() noexcept {
    switch (phase_) {
      case DoorPhase::Avoid:
        travel_references();
        break;
      case DoorPhase::Approach:
        retrying() ? reapproach_references() : travel_references();
        break;
      case DoorPhase::Grasp:
        ee_pose_ = trajectory_.grasp_pose();
        ee_twist_.setZero();
        hold_base_at_goal();
        break;
      case DoorPhase::Press:
      case DoorPhase::Push:
      case DoorPhase::Done:
        arc_references();
        break;
      default:
        hold(Status::Ok);
        break;
    }
  }

  // A and B: the base on its path; the end-effector carried by it (its initial pose moved with the
  // base), in B blended into the pre-grasp pose and then inserted onto the bar.
  void travel_references() noexcept {
    Vector2 base_position = base_start_.template head<2>();
    Vector2 base_velocity = Vector2::Zero();
    path_.sample(time_, base_position, base_velocity);
    base_pose_ << base_position, base_start_(2);
    base_rate_ << base_velocity, Scalar(0);
    Vector3 carried = ee_start_.position;
    carried.template head<2>() += base_position - base_start_.template head<2>();
    ee_pose_ = Pose<Scalar>{carried, ee_start_.orientation};
    ee_twist_.setZero();
    ee_twist_.template head<2>() = base_velocity;
    if (phase_ != DoorPhase::Approach) return;
    const Scalar elapsed = time_ - avoid_end_;
    if (elapsed > approach_move_) {
      trajectory_.insertion(elapsed - approach_move_, ee_pose_, ee_twist_);
      return;
    }
    const Pose<Scalar> pregrasp = trajectory_.pregrasp_pose();
    Vector3 carried_end = ee_start_.position;
    carried_end.template head<2>() += base_goal() - base_start_.template head<2>();
    const Vector3 offset = pregrasp.position - carried_end;
    Pose<Scalar> turned;
    Twist<Scalar> turn;
    minimum_jerk_pose(ee_start_, Pose<Scalar>{ee_start_.position, pregrasp.orientation}, elapsed,
                      approach_move_, turned, turn);
    const detail::MinimumJerk<Scalar> m = detail::minimum_jerk(elapsed, approach_move_);
    ee_pose_.position += m.progress * offset;
    ee_pose_.orientation = turned.orientation;
    ee_twist_.template head<3>() += m.rate * offset;
    ee_twist_.template tail<3>() = turn.template tail<3>();
  }

  // The end of B: planned for the first approach; for a re-approach after a miss, the back-out, the rest
  // and the new insertion.
  Scalar approach_end() const noexcept {
    if (!retrying()) return approach_end_;
    return reobserve_start_ + parameters_.reobserve_duration + parameters_.trajectory.insert_duration;
  }

  // B after a miss: grasp -> pre-grasp along the insertion reversed, the rest, pre-grasp -> grasp again;
  // the base waits at its goal.
  void reapproach_references() noexcept {
    const Scalar reinsert_start = reobserve_start_ + parameters_.reobserve_duration;
    if (time_ < reinsert_start) {
      // The insertion played backwards: its elapsed time runs from insert_duration down to 0 (and below,
      // at rest at the pre-grasp pose, during the rest).
      trajectory_.insertion(reobserve_start_ - time_, ee_pose_, ee_twist_);
      ee_twist_ = -ee_twist_;
    } else {
      trajectory_.insertion(time_ - reinsert_start, ee_pose_, ee_twist_);
    }
    hold_base_at_goal();
  }

  // D and E: the grasp frame on its arc, and the base's share of the swing (E only); the base waits
  // at its goal otherwise.
  void arc_references() noexcept {
    const Scalar press_elapsed = time_ - press_start_;
    const bool swinging = phase_ == DoorPhase::Push || phase_ == DoorPhase::Done;
    const Scalar swing_elapsed = swinging ? time_ - swing_start_ : Scalar(-1);
    door_reference_ = trajectory_.door_profile(swing_elapsed).progress;
    (void)lever_release_.update(time_, door_reference_);  // finite, as begin()'s inputs
    lever_reference_ = lever_at(trajectory_, press_elapsed).progress;
    Vector3 swung, swung_rate;
    arc_on(swing_, press_elapsed, swing_elapsed, ee_pose_, ee_twist_, swung, swung_rate);
    if (replanning_) blend_in_replan(press_elapsed, swing_elapsed, swung, swung_rate);
    hold_base_at_goal();
    if (!swinging) return;
    const Scalar f = parameters_.base_follow_fraction;
    base_pose_.template head<2>() += f * swung.template head<2>();
    base_rate_.template head<2>() = f * swung_rate.template head<2>();
  }

  // One trajectory's grasp frame and its swing share: the grasp point's displacement by the door's
  // swing, not by the lever press that may still be finishing when E starts (that share is zero, at
  // rest, at E's start, so the base starts smoothly).
  void arc_on(const DoorTrajectory<Scalar>& arc, Scalar press_elapsed, Scalar swing_elapsed,
              Pose<Scalar>& pose, Twist<Scalar>& twist, Vector3& swung, Vector3& swung_rate) const noexcept {
    const detail::MinimumJerk<Scalar> lever = lever_at(arc, press_elapsed);
    arc.door_arc(lever, swing_elapsed, pose, twist);
    swung = pose.position - arc.door().grasp_position(lever.progress, Scalar(0));
    swung_rate = twist.template head<3>() -
                 arc.door().grasp_twist(lever.progress, Scalar(0), lever.rate, Scalar(0)).template head<3>();
  }

  // The lever's angle and rate: the press's own timing, or once the latch has let go with
  // lever_release enabled, the release's profile.
  detail::MinimumJerk<Scalar> lever_at(const DoorTrajectory<Scalar>& arc,
                                       Scalar press_elapsed) const noexcept {
    if (lever_release_.begun()) return lever_release_.profile(time_);
    return arc.lever_profile(press_elapsed);
  }

  // The blend from the present swing onto the re-planned one (the EE reference and the base's share
  // alike); once complete the re-planned swing is the swing.
  void blend_in_replan(Scalar press_elapsed, Scalar swing_elapsed, Vector3& swung,
                       Vector3& swung_rate) noexcept {
    Pose<Scalar> to;
    Twist<Scalar> to_twist;
    Vector3 to_swung, to_swung_rate;
    arc_on(replanned_, press_elapsed, swing_elapsed, to, to_twist, to_swung, to_swung_rate);
    const detail::MinimumJerk<Scalar> s = detail::minimum_jerk(time_ - replan_start_, replan_duration_);
    const Pose<Scalar> from = ee_pose_;
    const Twist<Scalar> from_twist = ee_twist_;
    blend_poses(from, from_twist, to, to_twist, s, ee_pose_, ee_twist_);
    swung_rate += s.progress * (to_swung_rate - swung_rate) + s.rate * (to_swung - swung);
    swung += s.progress * (to_swung - swung);
    if (time_ - replan_start_ < replan_duration_) return;
    swing_ = replanned_;
    replanning_ = false;
  }

  void hold_base_at_goal() noexcept {
    base_pose_ << base_goal(), base_start_(2);
    base_rate_.setZero();
  }

  Parameters parameters_;
  DoorTrajectory<Scalar> trajectory_;  // the plan
  DoorTrajectory<Scalar> swing_;       // the arcs D and E follow: the plan's, or a re-plan's once blended in
  DoorTrajectory<Scalar> replanned_;   // the re-plan blending in (while replanning_)
  Path path_;
  Validation validation_;

  Pose<Scalar> ee_start_;
  Vector3 base_start_ = Vector3::Zero();
  Scalar avoid_end_ = Scalar(0);
  Scalar approach_move_ = Scalar(0);
  Scalar approach_end_ = Scalar(0);

  DoorPhase phase_ = DoorPhase::Idle;
  Scalar time_ = Scalar(0);
  Scalar phase_start_ = Scalar(0);
  Scalar press_start_ = Scalar(0);
  Scalar swing_start_ = Scalar(0);
  bool grasp_seen_ = false;
  bool latch_seen_ = false;
  int grasp_attempt_ = 1;
  Scalar reobserve_start_ = Scalar(0);
  bool replanning_ = false;
  Scalar replan_start_ = Scalar(0);
  Scalar replan_duration_ = Scalar(1);
  LeverRelease<Scalar> lever_release_;

  Pose<Scalar> ee_pose_;
  Twist<Scalar> ee_twist_ = Twist<Scalar>::Zero();
  Vector3 base_pose_ = Vector3::Zero();
  Vector3 base_rate_ = Vector3::Zero();
  Scalar lever_reference_ = Scalar(0);
  Scalar door_reference_ = Scalar(0);
};

template <int MaxObstacles_ = 8>
using DoorSequencerd = DoorSequencer<double, MaxObstacles_>;

}  // namespace vamm
