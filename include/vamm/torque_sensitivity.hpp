#pragma once
// Joint torque sensors' sensitivity from a known load (beyond the paper; its wrench estimate, Sec. 4.1,
// inherits every sensor's error). A strain-gauge joint torque sensor reads k_j tau_j + b_j. Its offset
// b_j drifts and is tared away at rest (WrenchEstimator::set_torque_offset); its sensitivity k_j, within
// a few per cent of 1 after the factory's calibration, scales every load the joint carries, so no tare
// removes it: 2 % of a shoulder's 15 N m under a push reads as 0.3 N m, which the pseudo-inverse turns
// into torque at the tool.
//
// The calibration hangs a known load on the tool (a calibration mass: the wrench w it exerts on the
// robot is [m g; r x m g] at the tool point, r the mass's offset from it) and, at each of a few poses
// held at rest, reads the joints without and with it. The readings change by
//   d = tau_measured(loaded) - tau_measured(unloaded) = k .* e,
//   e = tau_model(loaded) - tau_model(unloaded) - J^T w,
// e being what a perfect sensor would show: the load's torques -J^T w, plus the change of the model's
// gravity torques over the sag the load causes at the held pose (small, and known only through the
// model). The links' gravity and the model's own errors are in both readings and cancel, which a fit of
// readings against the model's gravity torques cannot offer: its gain absorbs the model's mass errors.
// Per joint, least squares over the poses: k_j = sum(w d_j e_j) / sum(w e_j^2), each pair weighed by
// the instants its readings average, w = 1 / (1 / n_unloaded + 1 / n_loaded): the noise's variance in d
// falls as 1 / w, so a rest averaged over 300 cycles counts as much as 300 single instants.
// A joint the load hardly turns (the Gen3's joint 1: its axis is vertical and a weight never loads it)
// is not identified and keeps k_j = 1. The pairs need not be rests: two runs of one motion, without and
// with the load, paired instant by instant, obey d = k .* e as well, with w the load's wrench in motion
// (its weight less its mass times its acceleration); a swing of joint 1 identifies it so.
// Fixed size, noexcept and allocation-free; not a hot-path object, but firmware-safe.
#include <Eigen/Core>
#include <cmath>

#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename Scalar_>
struct TorqueSensitivityConfig {
  using Scalar = Scalar_;
  // A joint is identified once the load's expected torque changes on it reach this, as the root sum of
  // squares over the poses. k's standard error is the reading's error over that: averaging 0.3 s of a
  // 0.1 N m-noise sensor at 1 kHz leaves about 0.006 N m per reading, 0.4 % of k at 2 N m.
  Scalar min_load_torque = Scalar(2);
  // A fitted k further than this from 1 is refused: a strain gauge's factory calibration holds it within
  // a few per cent, so a larger one says the load's mass or offset is wrong, or the sensor is faulty.
  Scalar max_sensitivity_error = Scalar(0.1);

  Validation validate() const noexcept {
    if (!detail::finite_positive(min_load_torque))
      return Validation::failure("min_load_torque", double(min_load_torque), "must be finite and > 0");
    if (!detail::finite_positive(max_sensitivity_error) || !(max_sensitivity_error < Scalar(1)))
      return Validation::failure("max_sensitivity_error", double(max_sensitivity_error),
                                 "must be finite and in (0, 1)");
    return {};
  }
};

template <typename Scalar_, int Joints_>
class TorqueSensitivityCalibration {
  static_assert(Joints_ > 0, "TorqueSensitivityCalibration needs a fixed, positive number of joints");

 public:
  using Scalar = Scalar_;
  static constexpr int kJoints = Joints_;
  using Config = TorqueSensitivityConfig<Scalar>;
  using JointVector = Eigen::Matrix<Scalar, Joints_, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, Joints_>;
  using Wrench = Eigen::Matrix<Scalar, 6, 1>;

  // The joints' readings and the model's torques at one rest, each averaged over the rest's `samples`
  // instants (1: a single instant).
  struct RestReading {
    JointVector measured = JointVector::Zero();
    JointVector model = JointVector::Zero();
    Scalar samples = Scalar(1);
  };

  explicit TorqueSensitivityCalibration(const Config& config = Config())
      : config_(config), validation_(config.validate()) {
    require(validation_);
  }

  Validation validate() const noexcept { return validation_; }
  const Config& config() const noexcept { return config_; }

  // One pose held at rest, without and then with the load; `jacobian` is the tool Jacobian (6 x n, world
  // axes, rows [v; w]) and `load` the wrench the load exerts on the robot at the tool point, world axes.
  // NonFiniteInput (also for a count of samples that is not finite and > 0) leaves the calibration as
  // it was.
  template <typename DerivedJacobian, typename DerivedWrench>
  Status add_pose(const RestReading& unloaded, const RestReading& loaded,
                  const Eigen::MatrixBase<DerivedJacobian>& jacobian,
                  const Eigen::MatrixBase<DerivedWrench>& load) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (!unloaded.measured.allFinite() || !unloaded.model.allFinite() || !loaded.measured.allFinite() ||
        !loaded.model.allFinite() || !jacobian.allFinite() || !load.allFinite() ||
        !detail::finite_positive(unloaded.samples) || !detail::finite_positive(loaded.samples))
      return Status::NonFiniteInput;
    const Jacobian j = jacobian;
    const Wrench w = load;
    const JointVector expected = loaded.model - unloaded.model - j.transpose() * w;
    const JointVector read = loaded.measured - unloaded.measured;
    const Scalar weight = Scalar(1) / (Scalar(1) / unloaded.samples + Scalar(1) / loaded.samples);
    weighted_read_times_expected_ += weight * read.cwiseProduct(expected);
    weighted_expected_squared_ += weight * expected.cwiseAbs2();
    expected_squared_ += expected.cwiseAbs2();
    ++poses_;
    return Status::Ok;
  }

  int poses() const noexcept { return poses_; }
  void reset() noexcept {
    weighted_read_times_expected_.setZero();
    weighted_expected_squared_.setZero();
    expected_squared_.setZero();
    poses_ = 0;
  }

  // Root sum of squares of the expected torque changes per joint over the poses so far.
  JointVector load_torque() const noexcept { return expected_squared_.cwiseSqrt(); }
  bool identified(int joint) const noexcept {
    return joint >= 0 && joint < kJoints && std::sqrt(expected_squared_(joint)) >= config_.min_load_torque;
  }

  // k per joint (1 where not identified), the reading's scale that WrenchEstimator::set_torque_sensitivity
  // divides out. A k further from 1 than max_sensitivity_error fails, naming the joint, and leaves
  // `sensitivity` as it was.
  Validation fit(JointVector& sensitivity) const noexcept {
    if (!validation_.valid()) return validation_;
    JointVector k = JointVector::Ones();
    for (int joint = 0; joint < kJoints; ++joint) {
      if (!identified(joint)) continue;
      k(joint) = weighted_read_times_expected_(joint) / weighted_expected_squared_(joint);
      if (!(std::abs(k(joint) - Scalar(1)) <= config_.max_sensitivity_error))
        return Validation::failure(joint_name(joint), double(k(joint)),
                                   "is further from 1 than max_sensitivity_error: a wrong load or a faulty "
                                   "sensor");
    }
    sensitivity = k;
    return {};
  }

 private:
  static const char* joint_name(int joint) noexcept {
    constexpr const char* kNames[] = {"sensitivity of joint 1", "sensitivity of joint 2",
                                      "sensitivity of joint 3", "sensitivity of joint 4",
                                      "sensitivity of joint 5", "sensitivity of joint 6",
                                      "sensitivity of joint 7", "sensitivity of joint 8"};
    return joint < 8 ? kNames[joint] : "sensitivity of a joint past the 8th";
  }

  Config config_;
  Validation validation_;
  JointVector weighted_read_times_expected_ = JointVector::Zero();
  JointVector weighted_expected_squared_ = JointVector::Zero();
  JointVector expected_squared_ = JointVector::Zero();  // unweighted: the load's torques themselves
  int poses_ = 0;
};

}  // namespace vamm
