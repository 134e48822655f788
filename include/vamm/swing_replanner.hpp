#pragma once
// Re-planning the door's swing online from the door's own motion. The swing of phase E is planned from
// an estimated door (Sec. 4.3: the hinge is not visible from the handle), and the admittance absorbs
// what the estimate gets wrong: with the hinge radius 3 cm long, the reference leaves the handle's true
// arc by 2 cm over a 40 degree swing. Once the handle is held, its path tells where the hinge is.
//
// Each cycle of E the replanner takes the measured tool pose on the bar, turns it into the lever axis
// point it implies (Door::lever_axis_point_held: a point on the panel, on a circle about the hinge
// whatever the lever does, where the grasp point spirals as the lever keeps turning) and fits the circle
// (HingeEstimator). The first cycle's point is the door's closed pose in the plan (the swing starts at
// door angle 0). The fit takes only the cycles once the lever reference stands still for good
// (DoorSequencer::lever_settled): the implied point is exact only for a grip at the plan's grasp radius,
// and a grip d off it along the bar moves the point by d times the lever's turn. With the lever let go
// (lever_release) that turn is 0.4 rad early in E; a few millimetres of such points over the first
// degrees of the swing put the fitted centre centimetres off. When the fit is ready, the estimate is
// re-anchored on the fitted hinge and that point (door_about_hinge), and the sequencer's swing
// re-planned about it (DoorSequencer::replan_swing), blended in over blend_duration. Once per task: later samples refine the fit by millimetres, against
// the centimetres of the first correction.
//
// The tool pose is taken in the plan's frame: a caller that carries the sequencer's reference by an
// offset (the handle as seen before grasping) passes the measured pose less that offset.
#include <cmath>

#include "vamm/base_path.hpp"
#include "vamm/door.hpp"
#include "vamm/door_sequencer.hpp"
#include "vamm/error.hpp"
#include "vamm/hinge_estimator.hpp"
#include "vamm/pose.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename Scalar_>
struct SwingReplannerConfig {
  using Scalar = Scalar_;
  HingeEstimatorConfig<Scalar> estimator;
  // The re-plan's blend [s]. It must be slow against the held tool's contact mode: the admittance's
  // mass against the stiff grasp, lightly damped, about 1 Hz with the paper's gains. In the door
  // experiment (fixed law, seed 1, a 5 mm correction) a 0.5 s blend rang it to 2.8 N m of torque and 1 s
  // to 0.87 N m, where 2 s and 4 s leave the trial's own 0.72 N m peak.
  Scalar blend_duration = Scalar(2.0);

  Validation validate() const noexcept {
    const Validation own_estimator = estimator.validate();
    if (!own_estimator.valid()) return own_estimator;
    if (!detail::finite_positive(blend_duration))
      return Validation::failure("blend_duration", double(blend_duration), "must be finite and > 0");
    return Validation{};
  }
};

template <typename Scalar_>
class SwingReplanner {
 public:
  using Scalar = Scalar_;
  using Config = SwingReplannerConfig<Scalar>;
  using Vector3 = vamm::Vector3<Scalar>;

  // estimate: the door the sequencer was planned from.
  explicit SwingReplanner(const Door<Scalar>& estimate, const Config& config = Config())
      : estimate_(estimate), config_(config), estimator_(config.estimator) {
    validation_ = config_.validate();
    require(validation_);
  }

  // One control cycle, after the sequencer's update: in E, the tool pose (plan frame) into the fit and,
  // the fit ready, the re-plan. Outside E nothing happens. A non-finite pose changes nothing.
  template <int MaxObstacles>
  Status update(DoorSequencer<Scalar, MaxObstacles>& sequencer, const Pose<Scalar>& tool) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (sequencer.phase() != DoorPhase::Push || replanned_) return Status::Ok;
    if (!tool.is_finite()) return Status::NonFiniteInput;
    const Vector3 point = estimate_.lever_axis_point_held(tool);
    if (!closed_point_taken_) {
      closed_point_ = point;
      closed_point_taken_ = true;
    }
    if (!sequencer.lever_settled()) return Status::Ok;
    const Status added = estimator_.add(point.template head<2>());
    if (!ok(added) || !estimator_.ready()) return added;
    replan(sequencer);
    return Status::Ok;
  }

  // Whether the swing was re-planned, and the outcome of the latest attempt (Ok before any). A
  // re-anchored door that fails validation (InvalidConfiguration) is tried again on the next cycle's fit.
  bool replanned() const noexcept { return replanned_; }
  PlanStatus replan_status() const noexcept { return replan_status_; }
  // The sequencer's door reference at the re-plan (zero before; the door re-planned about is the
  // sequencer's swing_door()), and the lever axis point as E started.
  Scalar replan_door_angle() const noexcept { return replan_door_angle_; }
  const Vector3& closed_lever_axis_point() const noexcept { return closed_point_; }
  const HingeEstimator<Scalar>& estimator() const noexcept { return estimator_; }
  const Door<Scalar>& estimate() const noexcept { return estimate_; }  // the door planned from
  const Config& config() const noexcept { return config_; }

 private:
  template <int MaxObstacles>
  void replan(DoorSequencer<Scalar, MaxObstacles>& sequencer) noexcept {
    const DoorParameters<Scalar> door =
        door_about_hinge(estimate_.parameters(), estimator_.center(), closed_point_);
    if (!door.validate().valid()) {
      replan_status_ = PlanStatus::InvalidConfiguration;
      return;
    }
    replan_status_ = sequencer.replan_swing(Door<Scalar>(door), config_.blend_duration);
    if (replan_status_ != PlanStatus::Ok) return;
    replanned_ = true;
    replan_door_angle_ = sequencer.door_reference();
  }

  Door<Scalar> estimate_;
  Config config_;
  Validation validation_;
  HingeEstimator<Scalar> estimator_;
  Vector3 closed_point_ = Vector3::Zero();
  bool closed_point_taken_ = false;
  bool replanned_ = false;
  PlanStatus replan_status_ = PlanStatus::Ok;
  Scalar replan_door_angle_ = Scalar(0);
};

}  // namespace vamm
