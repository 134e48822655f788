// The replanner's cycle must not touch the heap: Eigen's runtime check is an eigen_assert, so
// assertions stay on here (a forbidden allocation aborts the executable, failing the test).
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include "vamm/swing_replanner.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using Pose = vamm::Pose<double>;
using Phase = vamm::DoorPhase;
using Sequencer = vamm::DoorSequencer<double, 4>;
using Replanner = vamm::SwingReplanner<double>;

const double kPi = std::acos(-1.0);
const double kDt = 1e-3;

Pose start_pose() {
  return Pose{Vec3(0.738, -0.025, 1.195), vamm::from_euler_xyz(-kPi / 2, kPi / 2, -kPi / 2)};
}

// The estimate of the door experiment: hinge radius 3 cm long, handle 2 cm low; here also the hinge 1 cm
// off across the panel and the panel 1 deg off.
vamm::DoorParameters<double> estimate() {
  vamm::DoorParameters<double> p;
  p.lever_axis_distance += 0.03;
  p.lever_height -= 0.02;
  p.hinge_position.x() += 0.01;
  p.yaw += kPi / 180.0;
  return p;
}

struct Outcome {
  Pose end_reference;       // the sequencer's EE reference at the end of the task
  double worst_gap = 0.0;   // the largest distance of the EE reference from the true handle in E [m]
  double final_gap = 0.0;   // that distance at the end
  double settled_door = -1.0;  // the door reference on the first cycle of E with the lever settled
  vamm::HingeEstimator<double> every_sample;  // a fit over every cycle of E, the lever settled or not
};

// A robot holding the handle of the true door: the measured tool pose is the true door's grasp frame at
// the sequencer's lever and door angles (the door swings as planned, the handle on its true arc), with
// noise of noise_m per axis on the position; grasp and latch come on time. The plan's frame is the world.
Outcome run(Sequencer& sequencer, Replanner* replanner, const vamm::Door<double>& truth, double noise_m,
            unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Outcome outcome;
  Eigen::internal::set_is_malloc_allowed(false);
  while (!sequencer.finished() && sequencer.time() < 120.0) {
    vamm::DoorEvents events;
    events.grasp_engaged = sequencer.phase() >= Phase::Grasp;
    events.latch_released = truth.lever_past_release(sequencer.lever_reference());
    REQUIRE(sequencer.update(events, kDt) == vamm::Status::Ok);
    Pose tool = truth.grasp_pose(sequencer.lever_reference(), sequencer.door_reference());
    tool.position += noise_m * Vec3(noise(rng), noise(rng), noise(rng));
    if (replanner != nullptr) REQUIRE(replanner->update(sequencer, tool) == vamm::Status::Ok);
    if (sequencer.phase() == Phase::Push) {
      if (sequencer.lever_settled() && outcome.settled_door < 0)
        outcome.settled_door = sequencer.door_reference();
      if (replanner != nullptr)
        (void)outcome.every_sample.add(replanner->estimate().lever_axis_point_held(tool).head<2>());
      const double gap =
          (sequencer.ee_pose().position -
           truth.grasp_position(sequencer.lever_reference(), sequencer.door_reference()))
              .norm();
      outcome.worst_gap = std::max(outcome.worst_gap, gap);
      outcome.final_gap = gap;
    }
  }
  Eigen::internal::set_is_malloc_allowed(true);
  REQUIRE(sequencer.phase() == Phase::Done);
  outcome.end_reference = sequencer.ee_pose();
  return outcome;
}

}  // namespace

TEST_CASE("swing replanner: from exact samples the swing ends on the true door's arc", "[swing_replanner]") {
  const vamm::Door<double> truth, planned(estimate());
  Sequencer without{planned};
  REQUIRE(without.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  const Outcome plain = run(without, nullptr, truth, 0.0);
  // Without a re-plan the reference ends centimetres off the handle (the estimate's errors).
  CHECK(plain.final_gap > 0.02);

  Sequencer sequencer{planned};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  Replanner replanner(planned);
  const Outcome replanned = run(sequencer, &replanner, truth, 0.0);
  REQUIRE(replanner.replanned());
  CHECK(replanner.replan_status() == vamm::PlanStatus::Ok);
  // The fit takes the cycles from the one the press reaches its throw (lever_settled), and is ready once
  // the lever point has swung through the estimator's 15 deg from there (its other tests pass earlier
  // on exact samples), about the true hinge, through the true closed lever point.
  const double min_arc = replanner.config().estimator.min_arc;
  REQUIRE(replanned.settled_door > 0.0);
  CHECK(replanner.replan_door_angle() >= replanned.settled_door + min_arc);
  CHECK(replanner.replan_door_angle() < replanned.settled_door + min_arc + 0.01);
  CHECK((replanner.estimator().center() - truth.hinge_position().head<2>()).norm() < 1e-9);
  CHECK((replanner.closed_lever_axis_point() - truth.lever_axis_point(0.0)).norm() < 1e-12);
  const double swing = sequencer.parameters().trajectory.swing_angle;
  CHECK((replanned.end_reference.position - truth.grasp_position(kPi / 4, swing)).norm() < 1e-9);
  CHECK(vamm::quat_log(vamm::error_quaternion(replanned.end_reference.orientation,
                                              truth.grasp_orientation(kPi / 4, swing)))
            .norm() < 1e-9);
  CHECK(replanned.final_gap < 1e-9);
  // Up to the re-plan the reference is as far off as without it, no further.
  CHECK(replanned.worst_gap <= plain.worst_gap + 1e-12);
}

TEST_CASE("swing replanner: with noisy samples the end is as close as the fit", "[swing_replanner]") {
  const vamm::Door<double> truth, planned(estimate());
  for (const unsigned seed : {1u, 2u, 3u}) {
    CAPTURE(seed);
    Sequencer sequencer{planned};
    REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
    Replanner replanner(planned);
    // 0.5 mm per axis, a tool pose from joint encoders on a stiff grasp.
    const Outcome outcome = run(sequencer, &replanner, truth, 0.0005, seed);
    REQUIRE(replanner.replanned());
    const double center_error =
        (replanner.estimator().center() - truth.hinge_position().head<2>()).norm();
    // Within 4 standard errors of the fit's own (HingeEstimator's noise test), itself under 5 mm.
    CHECK(center_error < 4.0 * replanner.estimator().center_error());
    // The re-anchored door swings about the fitted centre: the end is off by about the centre's error,
    // its radius's and the closed point's noise, against 2.5 cm without the re-plan.
    CHECK(outcome.final_gap < 2.0 * center_error + 0.005);
    CHECK(outcome.final_gap < 0.01);
  }
}

TEST_CASE("swing replanner: a grip off the grasp radius, the lever let go: the fit waits for it to settle",
          "[swing_replanner]") {
  // The tool holds the bar 1 cm further from the lever axis than the plan's grasp radius. The implied
  // lever axis point is then off by 1 cm along the bar, turning with the lever: on a circle about the
  // true hinge while the lever stands still, off it by 1 cm times the lever's turn while it turns.
  vamm::DoorParameters<double> gripped;
  gripped.grasp_radius += 0.01;
  const vamm::Door<double> truth(gripped), planned(estimate());
  vamm::DoorSequencerParameters<double> p;
  p.lever_release.enabled = true;
  Sequencer sequencer{planned, p};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  Replanner replanner(planned);
  const Outcome outcome = run(sequencer, &replanner, truth, 0.0);
  REQUIRE(replanner.replanned());
  const Eigen::Vector2d hinge = truth.hinge_position().head<2>();
  // Over the settled cycles only, the fit finds the true hinge.
  CHECK((replanner.estimator().center() - hinge).norm() < 1e-9);
  CHECK(replanner.replan_door_angle() >= outcome.settled_door + replanner.config().estimator.min_arc);
  // Over every cycle of E, through the release's stop and return, it is millimetres off.
  REQUIRE(outcome.every_sample.ready());
  CHECK((outcome.every_sample.center() - hinge).norm() > 1e-3);
}

TEST_CASE("swing replanner: a right plan is re-planned onto itself", "[swing_replanner]") {
  const vamm::Door<double> truth;
  Sequencer sequencer{truth};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  Replanner replanner(truth);
  const Outcome outcome = run(sequencer, &replanner, truth, 0.0);
  REQUIRE(replanner.replanned());
  CHECK(outcome.worst_gap < 1e-9);
}

TEST_CASE("swing replanner: bad inputs", "[swing_replanner]") {
  vamm::SwingReplannerConfig<double> config;
  config.blend_duration = 0.0;
  CHECK_THROWS_WITH(Replanner(vamm::Door<double>(), config), Catch::Contains("blend_duration"));
  config = vamm::SwingReplannerConfig<double>();
  config.estimator.min_arc = -1.0;
  CHECK_THROWS_WITH(Replanner(vamm::Door<double>(), config), Catch::Contains("min_arc"));

  const vamm::Door<double> door;
  Sequencer sequencer{door};
  REQUIRE(sequencer.plan(start_pose(), Vec3(0, 0, 0)) == vamm::PlanStatus::Ok);
  Replanner replanner(door);
  const Pose held = door.grasp_pose(0.7, 0.0);
  // Outside E the tool pose is not taken.
  CHECK(replanner.update(sequencer, held) == vamm::Status::Ok);
  CHECK(replanner.estimator().samples() == 0);
  vamm::DoorEvents events;
  while (sequencer.phase() != Phase::Push) {
    events.grasp_engaged = sequencer.phase() >= Phase::Grasp;
    events.latch_released = door.lever_past_release(sequencer.lever_reference());
    REQUIRE(sequencer.update(events, kDt) == vamm::Status::Ok);
  }
  const Pose bad{Vec3(std::nan(""), 0.0, 1.0), held.orientation};
  CHECK(replanner.update(sequencer, bad) == vamm::Status::NonFiniteInput);
  CHECK(replanner.estimator().samples() == 0);
  // While the press still turns the lever in E the pose is not fitted; once it has settled it is.
  REQUIRE_FALSE(sequencer.lever_settled());
  CHECK(replanner.update(sequencer, held) == vamm::Status::Ok);
  CHECK(replanner.estimator().samples() == 0);
  while (!sequencer.lever_settled()) REQUIRE(sequencer.update(events, kDt) == vamm::Status::Ok);
  CHECK(replanner.update(sequencer, held) == vamm::Status::Ok);
  CHECK(replanner.estimator().samples() == 1);
  CHECK_FALSE(replanner.replanned());
}

TEST_CASE("float swing replanner re-plans onto the true door", "[swing_replanner]") {
  const vamm::Door<float> truth;
  vamm::DoorParameters<float> off;
  off.lever_axis_distance += 0.03f;
  const vamm::Door<float> planned(off);
  vamm::DoorSequencer<float, 4> sequencer{planned};
  const Pose start = start_pose();
  const vamm::Pose<float> start_f{start.position.cast<float>(), start.orientation.cast<float>()};
  REQUIRE(sequencer.plan(start_f, Eigen::Vector3f::Zero()) == vamm::PlanStatus::Ok);
  vamm::SwingReplanner<float> replanner(planned);
  vamm::DoorEvents events;
  while (!sequencer.finished() && sequencer.time() < 120.0f) {
    events.grasp_engaged = sequencer.phase() >= Phase::Grasp;
    events.latch_released = truth.lever_past_release(sequencer.lever_reference());
    REQUIRE(sequencer.update(events, 1e-3f) == vamm::Status::Ok);
    const vamm::Pose<float> tool = truth.grasp_pose(sequencer.lever_reference(), sequencer.door_reference());
    REQUIRE(replanner.update(sequencer, tool) == vamm::Status::Ok);
  }
  REQUIRE(replanner.replanned());
  const float swing = sequencer.parameters().trajectory.swing_angle;
  // Float's fit resolves the centre to about sqrt(epsilon) r (HingeEstimator): a fraction of a millimetre.
  CHECK((sequencer.ee_pose().position - truth.grasp_position(0.7853982f, swing)).norm() < 1e-3f);
}
