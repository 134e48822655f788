// The sequencer's cycle must not touch the heap: Eigen's runtime check is an eigen_assert, so
// assertions stay on here (a forbidden allocation aborts the executable, failing the test).
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "vamm/door_sequencer.hpp"

namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Pose = vamm::Pose<double>;
using Twist = vamm::Twist<double>;
using Phase = vamm::DoorPhase;
using Sequencer = vamm::DoorSequencer<double, 4>;

const double kPi = std::acos(-1.0);
const double kDt = 1e-3;

struct Sample {
  double t;
  Phase phase;
  Pose ee;
  Twist ee_twist;
  Vec3 base;
  Vec3 base_rate;
  bool retrying;
};

// The Gen3 tool pose at q0 on the simulated base (arm 0.20 m ahead of the base centre, deck 0.30 m).
Pose start_pose() {
  return Pose{Vec3(0.738, -0.025, 1.195), vamm::from_euler_xyz(-kPi / 2, kPi / 2, -kPi / 2)};
}

vamm::GroundBox<double> obstacle(double y) {
  vamm::GroundBox<double> b;
  b.center = Vec2(0.7, y);
  b.half_extents = Vec2(0.15, 0.15);
  return b;
}

// An ideal robot: it tracks the references exactly, the grasp engages within 1 cm of the door's grasp
// point, the latch lets go once the lever is past its release angle.
template <typename Events>
std::vector<Sample> run(Sequencer& sequencer, const Events& events, double until) {
  std::vector<Sample> log;
  log.reserve(static_cast<std::size_t>(until / kDt) + 2);
  log.push_back({sequencer.time(), sequencer.phase(), sequencer.ee_pose(), sequencer.ee_twist(),
                 sequencer.base_pose(), sequencer.base_rate(), sequencer.retrying()});
  Eigen::internal::set_is_malloc_allowed(false);
  while (sequencer.time() < until && !sequencer.finished()) {
    const vamm::Status status = sequencer.update(events(sequencer), kDt);
    Eigen::internal::set_is_malloc_allowed(true);
    REQUIRE(status == vamm::Status::Ok);
    log.push_back({sequencer.time(), sequencer.phase(), sequencer.ee_pose(), sequencer.ee_twist(),
                   sequencer.base_pose(), sequencer.base_rate(), sequencer.retrying()});
    Eigen::internal::set_is_malloc_allowed(false);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  return log;
}

vamm::DoorEvents ideal_events(const Sequencer& s) {
  vamm::DoorEvents e;
  e.grasp_engaged = (s.ee_pose().position - s.door().grasp_position(0.0, 0.0)).norm() < 0.01;
  e.latch_released = s.door().lever_past_release(s.lever_reference());
  return e;
}

double first_time(const std::vector<Sample>& log, Phase phase) {
  for (const Sample& s : log)
    if (s.phase == phase) return s.t;
  return -1.0;
}

// The minimum-jerk progress s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, written out here.
double minimum_jerk_progress(double tau) { return tau * tau * tau * (10 - 15 * tau + 6 * tau * tau); }

// The time into a minimum-jerk move of the given duration at which its progress reaches fraction, by
// bisection.
double minimum_jerk_time(double fraction, double duration) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double tau = 0.5 * (lo + hi);
    (minimum_jerk_progress(tau) < fraction ? lo : hi) = tau;
  }
  return lo * duration;
}

// The time into the press at which the lever profile reaches the release angle.
double release_time(double press_duration) { return minimum_jerk_time(35.0 / 45.0, press_duration); }

// Consecutive references: the largest change of the twists between cycles (a jump would be of the
// order of the speeds, 0.01-0.3 m/s; smooth references change by acceleration times dt), and the largest
// mismatch of the EE and base pose changes with the mean twist times dt (the trapezoidal rule, O(dt^3)).
struct Continuity {
  double jump = 0.0, mismatch = 0.0, base_mismatch = 0.0;
};

Continuity continuity(const std::vector<Sample>& log) {
  Continuity worst;
  for (std::size_t k = 1; k < log.size(); ++k) {
    const Sample& a = log[k - 1];
    const Sample& b = log[k];
    worst.jump = std::max(worst.jump, (b.ee_twist - a.ee_twist).norm());
    worst.jump = std::max(worst.jump, (b.base_rate - a.base_rate).norm());
    Twist change;
    change.head<3>() = (b.ee.position - a.ee.position) / kDt;
    change.tail<3>() = vamm::quat_log(vamm::error_quaternion(b.ee.orientation, a.ee.orientation)) / kDt;
    worst.mismatch = std::max(worst.mismatch, (change - 0.5 * (a.ee_twist + b.ee_twist)).norm());
    const Vec3 base_change = (b.base - a.base) / kDt;
    worst.base_mismatch =
        std::max(worst.base_mismatch, (base_change - 0.5 * (a.base_rate + b.base_rate)).norm());
  }
  return worst;
}

}  // namespace

TEST_CASE("door sequencer: phases A to E in order, on time and on events", "[door_sequencer]") {
  Sequencer sequencer{vamm::Door<double>()};
  sequencer.add_obstacle(obstacle(-0.35));
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  CHECK(sequencer.phase() == Phase::Avoid);
  const std::vector<Sample> log = run(sequencer, ideal_events, 120.0);
  REQUIRE(sequencer.phase() == Phase::Done);

  // The phases come in order, each once.
  std::vector<Phase> order;
  for (const Sample& s : log)
    if (order.empty() || order.back() != s.phase) order.push_back(s.phase);
  CHECK(order == std::vector<Phase>{Phase::Avoid, Phase::Approach, Phase::Grasp, Phase::Press, Phase::Push,
                                    Phase::Done});
  const auto& path = sequencer.base_path();
  const auto& p = sequencer.parameters();
  REQUIRE(path.segment_count() >= 2);
  const double a_end = path.segment_start_time(path.segment_count() - 1);
  const double b_move = std::max(path.segment_duration(path.segment_count() - 1), p.approach_duration);
  const double b_end = a_end + b_move + p.trajectory.insert_duration;
  CHECK(first_time(log, Phase::Approach) == Approx(a_end).margin(kDt));
  CHECK(first_time(log, Phase::Grasp) == Approx(b_end).margin(kDt));
  // The grasp engages at the end of the insertion, so C lasts the gripper's closing time.
  const double d_start = first_time(log, Phase::Press);
  CHECK(d_start == Approx(b_end + p.grasp_duration).margin(2 * kDt));
  // E starts as the lever passes 35 deg, before the press arc has ended.
  const double e_start = first_time(log, Phase::Push);
  CHECK(e_start - d_start == Approx(release_time(p.trajectory.press_duration)).margin(2 * kDt));
  CHECK(first_time(log, Phase::Done) == Approx(e_start + p.trajectory.swing_duration).margin(2 * kDt));
  CHECK(sequencer.nominal_duration(Phase::Avoid) == Approx(a_end));
  CHECK(sequencer.nominal_duration(Phase::Approach) == Approx(b_end - a_end));
}

TEST_CASE("door sequencer: references continuous, twists consistent with the poses", "[door_sequencer]") {
  for (const double y : {-0.35, 0.05, 0.45}) {
    CAPTURE(y);
    Sequencer sequencer{vamm::Door<double>()};
    sequencer.add_obstacle(obstacle(y));
    REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
    const std::vector<Sample> log = run(sequencer, ideal_events, 120.0);
    REQUIRE(sequencer.phase() == Phase::Done);
    for (const Sample& s : log) {
      CHECK(s.base(2) == 0.0);
      CHECK(s.base_rate(2) == 0.0);
    }
    const Continuity worst = continuity(log);
    CHECK(worst.jump < 2e-3);
    CHECK(worst.mismatch < 1e-5);
    CHECK(worst.base_mismatch < 1e-5);
    // The base keeps the margin from the obstacle all along (rectangle gap, computed here).
    const vamm::GroundBox<double> box = obstacle(y);
    const Vec2 half = sequencer.base_path().parameters().footprint_half_extents;
    double least = 1e9;
    for (const Sample& s : log) {
      const double gx =
          std::max(0.0, std::abs(s.base.x() - box.center.x()) - half.x() - box.half_extents.x());
      const double gy =
          std::max(0.0, std::abs(s.base.y() - box.center.y()) - half.y() - box.half_extents.y());
      least = std::min(least, std::hypot(gx, gy));
    }
    CHECK(least >= sequencer.base_path().parameters().clearance_margin - 1e-9);
  }
}

TEST_CASE("door sequencer: the references land on the planned door's poses", "[door_sequencer]") {
  // Planned from an estimated door: hinge radius 3 cm longer, handle 2 cm lower (issue: compliance matters).
  vamm::DoorParameters<double> estimate;
  estimate.hinge_position.y() += 0.03;
  estimate.lever_axis_distance += 0.03;
  estimate.lever_height -= 0.02;
  const vamm::Door<double> door(estimate);
  Sequencer sequencer{door};
  const Pose start = start_pose();
  REQUIRE(sequencer.plan(start, Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  CHECK(sequencer.phase() == Phase::Approach);  // no obstacle: one leg, no avoidance phase
  // The base stops where the tool keeps its initial planar offset from the base at the grasp.
  const Vec2 reach = start.position.head<2>();
  CHECK((sequencer.base_goal() - (door.grasp_position(0, 0).head<2>() - reach)).norm() < 1e-12);
  std::vector<Sample> log = run(sequencer, ideal_events, 120.0);
  const auto at_phase_start = [&](Phase phase) {
    for (std::size_t k = 0; k < log.size(); ++k)
      if (log[k].phase == phase) return log[k];
    return log.back();
  };
  const Sample c = at_phase_start(Phase::Grasp);
  CHECK((c.ee.position - door.grasp_position(0, 0)).norm() < 1e-9);
  CHECK(vamm::quat_log(vamm::error_quaternion(c.ee.orientation, door.grasp_orientation(0, 0))).norm() < 1e-9);
  CHECK((c.base.head<2>() - sequencer.base_goal()).norm() < 1e-12);
  const Sample& end = log.back();
  const double swing = sequencer.parameters().trajectory.swing_angle;
  CHECK((end.ee.position - door.grasp_position(kPi / 4, swing)).norm() < 1e-9);
  CHECK(end.ee_twist.norm() == 0.0);
  // In E the base took half of the grasp point's planar motion by the swing.
  const Vec2 swing_motion = (door.grasp_position(kPi / 4, swing) - door.grasp_position(kPi / 4, 0)).head<2>();
  CHECK((end.base.head<2>() - sequencer.base_goal() - 0.5 * swing_motion).norm() < 1e-9);
  CHECK(sequencer.door_reference() == Approx(swing));
  CHECK(sequencer.lever_reference() == Approx(kPi / 4));
}

TEST_CASE("door sequencer: a re-planned swing blends onto the new door's arc", "[door_sequencer]") {
  // Planned about an estimate (hinge radius 3 cm long, handle 2 cm low, the panel 0.5 deg off), the swing
  // is re-planned 2 s into E about the true door, blending over 1 s.
  vamm::DoorParameters<double> estimate;
  estimate.lever_axis_distance += 0.03;
  estimate.lever_height -= 0.02;
  estimate.yaw += 0.5 * kPi / 180.0;
  const vamm::Door<double> truth;
  Sequencer sequencer{vamm::Door<double>(estimate)};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  vamm::PlanStatus in_press = vamm::PlanStatus::Ok, replanned = vamm::PlanStatus::NoPath,
                   again = vamm::PlanStatus::Ok;
  double replan_time = -1.0;
  // The re-plan runs inside run()'s heap-free cycles.
  const auto events = [&](Sequencer& s) {
    if (s.phase() == Phase::Press && in_press == vamm::PlanStatus::Ok) in_press = s.replan_swing(truth, 1.0);
    if (s.phase() == Phase::Push && s.phase_time() >= 2.0 && replan_time < 0.0) {
      replanned = s.replan_swing(truth, 1.0);
      again = s.replan_swing(truth, 1.0);
      replan_time = s.time();
    }
    return ideal_events(s);
  };
  const std::vector<Sample> log = run(sequencer, events, 120.0);
  REQUIRE(sequencer.phase() == Phase::Done);
  CHECK(in_press == vamm::PlanStatus::WrongPhase);
  CHECK(replanned == vamm::PlanStatus::Ok);
  CHECK(again == vamm::PlanStatus::Busy);
  CHECK_FALSE(sequencer.replanning());
  CHECK((sequencer.swing_door().hinge_position() - truth.hinge_position()).norm() == 0.0);
  // Continuous through the blend; the orientation's rate is first order in the 0.5 deg between the arcs.
  const Continuity worst = continuity(log);
  CHECK(worst.jump < 2e-3);
  CHECK(worst.mismatch < 1e-5);
  CHECK(worst.base_mismatch < 1e-5);
  // Before the re-plan the reference is on the estimate's arc, after the blend on the true door's, the
  // base with its share of the true swing.
  const vamm::Door<double> planned(estimate);
  const double swing = sequencer.parameters().trajectory.swing_angle;
  for (const Sample& s : log) {
    if (s.phase != Phase::Push || s.t > replan_time) continue;
    const double phi = sequencer.trajectory().lever_profile(s.t - first_time(log, Phase::Press)).progress;
    const double theta = sequencer.trajectory().door_profile(s.t - first_time(log, Phase::Push)).progress;
    CHECK((s.ee.position - planned.grasp_position(phi, theta)).norm() < 1e-9);
  }
  const Sample& end = log.back();
  CHECK((end.ee.position - truth.grasp_position(kPi / 4, swing)).norm() < 1e-9);
  CHECK(vamm::quat_log(vamm::error_quaternion(end.ee.orientation, truth.grasp_orientation(kPi / 4, swing)))
            .norm() < 1e-9);
  const Vec2 swing_motion =
      (truth.grasp_position(kPi / 4, swing) - truth.grasp_position(kPi / 4, 0)).head<2>();
  CHECK((end.base.head<2>() - sequencer.base_goal() - 0.5 * swing_motion).norm() < 1e-9);
}

TEST_CASE("door sequencer: a bad re-plan changes nothing", "[door_sequencer]") {
  Sequencer sequencer{vamm::Door<double>()};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  while (sequencer.phase() != Phase::Push)
    REQUIRE(sequencer.update(ideal_events(sequencer), kDt) == vamm::Status::Ok);
  vamm::DoorParameters<double> narrow;
  // The swing would pass this door's stop.
  narrow.opening_limit = 0.5 * sequencer.parameters().trajectory.swing_angle;
  vamm::DoorParameters<double> moved;
  moved.hinge_position.x() += 0.1;
  const vamm::Door<double> other(moved);
  CHECK(sequencer.replan_swing(vamm::Door<double>(narrow), 1.0) == vamm::PlanStatus::InvalidConfiguration);
  CHECK(sequencer.replan_swing(other, 0.0) == vamm::PlanStatus::InvalidConfiguration);
  CHECK(sequencer.replan_swing(other, std::nan("")) == vamm::PlanStatus::NonFiniteInput);
  CHECK_FALSE(sequencer.replanning());
  CHECK((sequencer.swing_door().hinge_position() - sequencer.door().hinge_position()).norm() == 0.0);
  const Pose before = sequencer.ee_pose();
  REQUIRE(sequencer.update(ideal_events(sequencer), kDt) == vamm::Status::Ok);
  const double theta = sequencer.door_reference();
  CHECK((sequencer.ee_pose().position - sequencer.door().grasp_position(sequencer.lever_reference(), theta))
            .norm() < 1e-12);
  CHECK((sequencer.ee_pose().position - before.position).norm() < 1e-3);
}

TEST_CASE("door sequencer: lever_release stops the press at the latch and turns the lever back once clear",
          "[door_sequencer]") {
  vamm::DoorSequencerParameters<double> p;
  p.lever_release.enabled = true;
  const vamm::LeverReleaseParameters<double>& release = p.lever_release;
  Sequencer sequencer{vamm::Door<double>(), p};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  struct Angles {
    double t, lever, door;
    Phase phase;
    bool settled;
  };
  std::vector<Angles> angles;
  angles.reserve(60000);
  const auto record = [&](const Sequencer& s) {
    angles.push_back({s.time(), s.lever_reference(), s.door_reference(), s.phase(), s.lever_settled()});
    return ideal_events(s);
  };
  const std::vector<Sample> log = run(sequencer, record, 120.0);
  REQUIRE(sequencer.phase() == Phase::Done);
  // The latch lets go (E starts) with the minimum-jerk press at phi = throw s(tau) and rate
  // v = throw 30 tau^2 (1 - tau)^2 / T; the stop phi' = v (1 - t / T_s)^2 then adds v T_s / 3.
  const double press = p.trajectory.press_duration;
  const double e_start = first_time(log, Phase::Push);
  const double tau = (e_start - first_time(log, Phase::Press)) / press;
  CHECK(tau * press == Approx(release_time(press)).margin(2 * kDt));
  const double at_release = kPi / 4 * minimum_jerk_progress(tau);
  const double rate = kPi / 4 * 30 * tau * tau * (1 - tau) * (1 - tau) / press;
  const double held = at_release + rate * release.stop_duration / 3;
  const double release_angle = 35.0 * kPi / 180;
  // Still continuous, and the twists still the poses' derivatives (as above). The stop's deceleration,
  // 2 v / T_s at its start, is the steepest the references take: each cycle's change of the twist stays
  // within it times dt (the grasp point's linear share, r = 0.10 m, adds a hundredth in the norm).
  const Continuity worst = continuity(log);
  CHECK(worst.jump < 1.01 * std::hypot(1.0, 0.1) * 2 * rate / release.stop_duration * kDt);
  CHECK(worst.mismatch < 1e-5);

  double largest = 0.0, least_while_latched = 1e9, return_start = -1.0;
  for (std::size_t k = 1; k < angles.size(); ++k) {
    const Angles& a = angles[k];
    if (a.t < e_start - kDt / 2) continue;
    largest = std::max(largest, a.lever);
    if (a.door < release.clear_door_angle) least_while_latched = std::min(least_while_latched, a.lever);
    if (return_start < 0 && a.lever < angles[k - 1].lever - 1e-12) return_start = angles[k - 1].t;
  }
  CHECK(largest == Approx(held).margin(1e-9));
  CHECK(largest < kPi / 4 - 0.05);  // short of the plan's throw
  // Held past the release angle until the bolt is clear: the latch cannot catch again.
  CHECK(least_while_latched >= release_angle - 1e-9);
  // The return starts on the first cycle with the door past the clear angle, the swing's minimum-jerk
  // progress reaching clear / swing.
  const double swing = p.trajectory.swing_angle;
  const double clear_time = minimum_jerk_time(release.clear_door_angle / swing, p.trajectory.swing_duration);
  CHECK(return_start == Approx(e_start + clear_time).margin(2 * kDt));
  // At rest at rest_angle from return_duration on, and the task ends on the door's pose for it.
  for (const Angles& a : angles)
    if (a.t > return_start + release.return_duration + kDt) CHECK(a.lever == Approx(release.rest_angle));
  // lever_settled: false until the return is over, true from then on (the lever reference constant).
  double settled_from = -1.0;
  for (const Angles& a : angles)
    if (a.settled && settled_from < 0) settled_from = a.t;
  CHECK(settled_from == Approx(return_start + release.return_duration).margin(2 * kDt));
  for (const Angles& a : angles) {
    CHECK(a.settled == (a.t >= settled_from));
    if (a.settled) CHECK(a.lever == Approx(release.rest_angle).margin(1e-12));
  }
  const vamm::Door<double> door;
  CHECK((log.back().ee.position - door.grasp_position(release.rest_angle, swing)).norm() < 1e-9);
  CHECK(vamm::quat_log(vamm::error_quaternion(log.back().ee.orientation,
                                              door.grasp_orientation(release.rest_angle, swing)))
            .norm() < 1e-9);

  vamm::DoorSequencerParameters<double> bad;
  bad.lever_release.rest_angle = -0.1;
  CHECK(std::string(bad.validate().field) == "lever_release.rest_angle");
  CHECK_THROWS_WITH(Sequencer(vamm::Door<double>(), bad), Catch::Contains("lever_release.rest_angle"));
  bad = vamm::DoorSequencerParameters<double>();
  bad.lever_release.stop_duration = 0.0;
  CHECK(std::string(bad.validate().field) == "lever_release.stop_duration");
}

TEST_CASE("door sequencer: with a return slower than the swing, the task ends with the lever at rest",
          "[door_sequencer]") {
  vamm::DoorSequencerParameters<double> p;
  p.lever_release.enabled = true;
  p.lever_release.return_duration = 2.0 * p.trajectory.swing_duration;  // still turning as the swing ends
  Sequencer sequencer{vamm::Door<double>(), p};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  double return_start = -1.0, previous_lever = 0.0;
  const auto record = [&](const Sequencer& s) {
    if (s.phase() == Phase::Push && return_start < 0 && s.lever_reference() < previous_lever - 1e-12)
      return_start = s.time() - kDt;
    previous_lever = s.lever_reference();
    return ideal_events(s);
  };
  const std::vector<Sample> log = run(sequencer, record, 120.0);
  REQUIRE(sequencer.phase() == Phase::Done);
  REQUIRE(return_start > 0.0);
  // The swing alone would have ended the task return_duration / 2 earlier; it waits for the return.
  const double swing_end = first_time(log, Phase::Push) + p.trajectory.swing_duration;
  CHECK(return_start + p.lever_release.return_duration > swing_end + 1.0);
  const double returned = return_start + p.lever_release.return_duration;
  CHECK(first_time(log, Phase::Done) == Approx(returned).margin(2 * kDt));
  CHECK(sequencer.lever_reference() == Approx(p.lever_release.rest_angle).margin(1e-12));
  CHECK(sequencer.lever_settled());
  // A clear angle the swing never reaches would never let the lever turn back: refused.
  vamm::DoorSequencerParameters<double> bad = p;
  bad.lever_release.clear_door_angle = bad.trajectory.swing_angle;
  CHECK(std::string(bad.validate().field) == "lever_release.clear_door_angle");
  CHECK_THROWS_WITH(Sequencer(vamm::Door<double>(), bad), Catch::Contains("trajectory.swing_angle"));
  bad.lever_release.enabled = false;  // held, the lever never turns back: no constraint
  CHECK(bad.validate().valid());
}

TEST_CASE("door sequencer: the held lever settles when the press reaches its throw", "[door_sequencer]") {
  Sequencer sequencer{vamm::Door<double>()};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  struct State {
    double t, lever;
    Phase phase;
    bool settled;
  };
  std::vector<State> states;
  states.reserve(60000);
  const auto record = [&](const Sequencer& s) {
    states.push_back({s.time(), s.lever_reference(), s.phase(), s.lever_settled()});
    return ideal_events(s);
  };
  const std::vector<Sample> log = run(sequencer, record, 120.0);
  REQUIRE(sequencer.phase() == Phase::Done);
  const double press_start = first_time(log, Phase::Press);
  const double press = sequencer.parameters().trajectory.press_duration;
  REQUIRE(first_time(log, Phase::Push) < press_start + press);  // the press ends in E
  for (const State& a : states) {
    CAPTURE(a.t);
    if (a.phase < Phase::Press || a.t < press_start + press - kDt / 2) CHECK_FALSE(a.settled);
    if (a.t > press_start + press + kDt / 2) {
      CHECK(a.settled);
      CHECK(a.lever == Approx(kPi / 4).margin(1e-12));  // at the throw for the rest of the task
    }
  }
}

TEST_CASE("door sequencer: timeouts", "[door_sequencer]") {
  const auto no_grasp = [](const Sequencer&) { return vamm::DoorEvents{}; };
  Sequencer sequencer{vamm::Door<double>()};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  std::vector<Sample> log = run(sequencer, no_grasp, 120.0);
  CHECK(sequencer.phase() == Phase::Aborted);
  // Two closings (the default): C's timeout, the re-approach (back out, rest, insert), C's timeout.
  const auto& q = sequencer.parameters();
  CHECK(sequencer.grasp_attempt() == 2);
  CHECK(
      first_time(log, Phase::Aborted) - first_time(log, Phase::Grasp) ==
      Approx(2 * q.grasp_timeout + 2 * q.trajectory.insert_duration + q.reobserve_duration).margin(3 * kDt));
  CHECK(log.back().ee_twist.norm() == 0.0);
  CHECK(log.back().base_rate.norm() == 0.0);
  // One closing: the first miss aborts.
  vamm::DoorSequencerParameters<double> once;
  once.grasp_attempts = 1;
  Sequencer single{vamm::Door<double>(), once};
  REQUIRE(single.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  log = run(single, no_grasp, 120.0);
  CHECK(single.phase() == Phase::Aborted);
  CHECK(first_time(log, Phase::Aborted) - first_time(log, Phase::Grasp) ==
        Approx(once.grasp_timeout).margin(2 * kDt));

  // The grasp engages but the latch never reports: E starts release_timeout after the press arc.
  const auto grasp_only = [](const Sequencer& s) {
    vamm::DoorEvents e;
    e.grasp_engaged = s.phase() == Phase::Grasp;
    return e;
  };
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  log = run(sequencer, grasp_only, 120.0);
  CHECK(sequencer.phase() == Phase::Done);
  const auto& p = sequencer.parameters();
  CHECK(first_time(log, Phase::Push) - first_time(log, Phase::Press) ==
        Approx(p.trajectory.press_duration + p.release_timeout).margin(2 * kDt));
}

TEST_CASE("door sequencer: a missed grasp backs out to the pre-grasp pose, rests and inserts again",
          "[door_sequencer]") {
  // The first closing misses (as when the handle is not where it was seen); the second engages.
  const auto second_closing = [](const Sequencer& s) {
    vamm::DoorEvents e = ideal_events(s);
    e.grasp_engaged = e.grasp_engaged && s.grasp_attempt() == 2;
    return e;
  };
  Sequencer sequencer{vamm::Door<double>()};
  sequencer.add_obstacle(obstacle(-0.35));
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  const std::vector<Sample> log = run(sequencer, second_closing, 120.0);
  REQUIRE(sequencer.phase() == Phase::Done);
  CHECK(sequencer.grasp_attempt() == 2);
  std::vector<Phase> order;
  for (const Sample& s : log)
    if (order.empty() || order.back() != s.phase) order.push_back(s.phase);
  CHECK(order == std::vector<Phase>{Phase::Avoid, Phase::Approach, Phase::Grasp, Phase::Approach,
                                    Phase::Grasp, Phase::Press, Phase::Push, Phase::Done});

  const auto& p = sequencer.parameters();
  const vamm::Door<double>& door = sequencer.door();
  const Vec3 grasp = door.grasp_position(0, 0);
  const Vec3 pregrasp = grasp - p.trajectory.pregrasp_distance * door.push_direction();
  const double miss = first_time(log, Phase::Grasp) + p.grasp_timeout;  // the first C's end
  const double rest = miss + p.trajectory.insert_duration;
  const double reinsert = rest + p.reobserve_duration;
  CHECK(sequencer.reobserve_start() == Approx(rest).margin(2 * kDt));
  double worst_jump = 0.0, worst_mismatch = 0.0, worst_rest = 0.0, worst_base = 0.0;
  double second_c = -1.0;
  bool flagged = true;  // retrying() all through the re-approach
  for (std::size_t k = 1; k < log.size(); ++k) {
    const Sample& a = log[k - 1];
    const Sample& b = log[k];
    worst_jump = std::max(worst_jump, (b.ee_twist - a.ee_twist).norm());
    Twist change;
    change.head<3>() = (b.ee.position - a.ee.position) / kDt;
    change.tail<3>() = vamm::quat_log(vamm::error_quaternion(b.ee.orientation, a.ee.orientation)) / kDt;
    worst_mismatch = std::max(worst_mismatch, (change - 0.5 * (a.ee_twist + b.ee_twist)).norm());
    if (b.t > miss + 2 * kDt && b.phase == Phase::Approach) {
      flagged = flagged && b.retrying;
      // The base waits at its goal; the tool moves along the push direction only.
      worst_base =
          std::max(worst_base, (b.base.head<2>() - sequencer.base_goal()).norm() + b.base_rate.norm());
      const Vec3 off = b.ee.position - grasp;
      worst_base =
          std::max(worst_base, (off - off.dot(door.push_direction()) * door.push_direction()).norm());
      if (b.t > rest + kDt && b.t < reinsert - kDt)
        worst_rest = std::max(worst_rest, (b.ee.position - pregrasp).norm() + b.ee_twist.norm());
    }
    if (a.phase == Phase::Approach && b.phase == Phase::Grasp && b.t > miss) {
      second_c = b.t;
      CHECK((b.ee.position - grasp).norm() < 1e-9);
      CHECK(b.ee_twist.norm() == 0.0);
      CHECK_FALSE(b.retrying);
    }
  }
  CHECK(worst_jump < 2e-3);  // at rest at both ends of the re-approach: no jump in the reference rate
  CHECK(worst_mismatch < 1e-5);
  CHECK(flagged);
  CHECK(worst_rest < 1e-9);
  CHECK(worst_base < 1e-9);
  CHECK(second_c == Approx(reinsert + p.trajectory.insert_duration).margin(2 * kDt));
  CHECK(first_time(log, Phase::Press) - miss > 0.0);
}

TEST_CASE("door sequencer: bad inputs leave the state alone and zero the rates", "[door_sequencer]") {
  Sequencer sequencer{vamm::Door<double>()};
  CHECK(sequencer.update(vamm::DoorEvents{}, kDt) == vamm::Status::InvalidConfiguration);
  CHECK(sequencer.phase() == Phase::Idle);
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  for (int k = 0; k < 2000; ++k) sequencer.update(vamm::DoorEvents{}, kDt);
  REQUIRE(sequencer.ee_twist().norm() > 0.0);
  const double t = sequencer.time();
  const Pose pose = sequencer.ee_pose();
  CHECK(sequencer.update(vamm::DoorEvents{}, std::nan("")) == vamm::Status::InvalidTimeStep);
  CHECK(sequencer.update(vamm::DoorEvents{}, -kDt) == vamm::Status::InvalidTimeStep);
  CHECK(sequencer.time() == t);
  CHECK((sequencer.ee_pose().position - pose.position).norm() == 0.0);
  CHECK(sequencer.ee_twist().norm() == 0.0);
  CHECK(sequencer.base_rate().norm() == 0.0);
  // The next good cycle resumes where the references were.
  CHECK(sequencer.update(vamm::DoorEvents{}, kDt) == vamm::Status::Ok);
  CHECK((sequencer.ee_pose().position - pose.position).norm() < 1e-3);
  Pose bad = start_pose();
  bad.position.x() = std::nan("");
  CHECK(sequencer.plan(bad, Vec3(0, 0, 0)) == vamm::PlanStatus::NonFiniteInput);
  sequencer.add_obstacle(obstacle(0.0));
  CHECK(sequencer.plan(start_pose(), Vec3(0.7, 0, 0)) == vamm::PlanStatus::StartBlocked);

  vamm::DoorSequencerParameters<double> p;
  p.base_follow_fraction = 1.5;
  CHECK(std::string(p.validate().field) == "base_follow_fraction");
  CHECK_THROWS_WITH(Sequencer(vamm::Door<double>(), p), Catch::Contains("base_follow_fraction"));
  p = vamm::DoorSequencerParameters<double>();
  p.grasp_timeout = 0.5;  // shorter than the gripper's closing time
  CHECK(std::string(p.validate().field) == "grasp_timeout");
  p = vamm::DoorSequencerParameters<double>();
  p.grasp_attempts = 0;
  CHECK(std::string(p.validate().field) == "grasp_attempts");
  CHECK_THROWS_WITH(Sequencer(vamm::Door<double>(), p), Catch::Contains("grasp_attempts = 0"));
  p = vamm::DoorSequencerParameters<double>();
  p.reobserve_duration = std::nan("");
  CHECK(std::string(p.validate().field) == "reobserve_duration");
  CHECK(vamm::phase_letter(Phase::Press) == 'D');
  CHECK(std::string(vamm::to_string(Phase::Push)) == "push");
}

TEST_CASE("float sequencer runs the task", "[door_sequencer]") {
  vamm::DoorSequencer<float, 2> sequencer{vamm::Door<float>()};
  const Pose start = start_pose();
  REQUIRE(sequencer.plan(vamm::Pose<float>{start.position.cast<float>(), start.orientation.cast<float>()},
                         Eigen::Vector3f::Zero()) == vamm::PlanStatus::Ok);
  vamm::DoorEvents events;
  events.grasp_engaged = true;
  events.latch_released = true;
  for (int k = 0; k < 60000 && !sequencer.finished(); ++k) sequencer.update(events, 1e-3f);
  CHECK(sequencer.phase() == Phase::Done);
  const vamm::Door<double> door;
  CHECK((sequencer.ee_pose().position.cast<double>() - door.grasp_position(kPi / 4, 0.7)).norm() < 1e-4);
}
