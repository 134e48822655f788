#pragma once
// One control cycle of the whole method (Sec. 2 and 3), generic over the mobile manipulator model
// (any base of base.hpp's interface, any chain) and the admittance gain law:
//   1. wrench f_ext -> gain law -> admittance (eq. 10, 11, 13-17): compliant EE pose and twist
//   2. PD task velocities (eq. 9): x'_e on the compliant pose, x'_b on the base reference (gain K_b)
//   3. prioritized resolution (eq. 5, 6) with J = [J_b G, J_m] (eq. 1) and [G_b, 0] (eq. 3)
//   4. v = [wheel speeds; arm joint speeds], within the model's velocity limits (and, while
//      JointPositionLimits is on, the bounds that keep the joints off their stops)
// Beyond the paper, an optional third level below the two tasks moves the arm up the gradient of its
// log-manipulability (ArmConditioning) and back into preferred joint ranges (JointRangeKeeping), and
// the arm's joint position limits can bound the joint velocities (JointPositionLimits), enforced by
// scaling or by saturation in the null space (LimitHandling).
// The eq. 9 gains are named tracking gains here, distinct from the admittance stiffness of eq. 10-11.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "vamm/admittance.hpp"
#include "vamm/error.hpp"
#include "vamm/joint_limits.hpp"
#include "vamm/joint_range.hpp"
#include "vamm/manipulability.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"
#include "vamm/redundancy.hpp"
#include "vamm/status.hpp"

namespace vamm {

// The pose error of eq. 9: [e_P; e_O] = [p_d - p; e_O(q_d, q)] with e_O of eq. 8.
template <typename Scalar_>
Vector6<Scalar_> pose_error(const Pose<Scalar_>& desired, const Pose<Scalar_>& actual) noexcept {
  Vector6<Scalar_> error;
  error.template head<3>() = desired.position - actual.position;
  error.template tail<3>() = orientation_error(desired.orientation, actual.orientation);
  return error;
}

// Eq. 9: [p'_d + K_P e_P; omega_d + K_O e_O], the EE task velocity x'_e of eq. 6.
template <typename Scalar_, typename DerivedK>
Twist<Scalar_> pose_tracking_velocity(const Pose<Scalar_>& desired, const Twist<Scalar_>& desired_twist,
                                      const Pose<Scalar_>& actual,
                                      const Eigen::MatrixBase<DerivedK>& tracking_gain) noexcept {
  return desired_twist + tracking_gain.cwiseProduct(pose_error(desired, actual));
}

// Base rows 0 .. Rows_ - 1 of q_b = [x, y, theta]: x, y for two rows, the whole base pose for three.
template <int Rows_>
constexpr BaseTaskRows<Rows_> leading_base_rows() noexcept {
  static_assert(Rows_ >= 1 && Rows_ <= 3, "a base task has 1 to 3 rows of q_b = [x, y, theta]");
  BaseTaskRows<Rows_> selection{};
  for (int r = 0; r < Rows_; ++r) selection.rows[std::size_t(r)] = std::uint8_t(r);
  return selection;
}

// The base-task error x_b^d - x_b of eq. 3's coordinates, with a heading row wrapped to (-pi, pi].
template <int Rows_, typename DerivedD, typename DerivedA>
Eigen::Matrix<typename DerivedD::Scalar, Rows_, 1> base_task_error(
    const BaseTaskRows<Rows_>& selection, const Eigen::MatrixBase<DerivedD>& desired,
    const Eigen::MatrixBase<DerivedA>& actual) noexcept {
  Eigen::Matrix<typename DerivedD::Scalar, Rows_, 1> error = desired - actual;
  for (int r = 0; r < Rows_; ++r)
    if (selection.rows[std::size_t(r)] == 2)
      error(r) = std::remainder(error(r), typename DerivedD::Scalar(2 * EIGEN_PI));
  return error;
}

// The gain law's parameters by default: Table 2 for fixed gains (whose AdmittanceGains{} are unit
// gains), the law's own defaults (the paper's presets) otherwise.
template <typename GainLaw_>
typename GainLaw_::Parameters default_gain_parameters(const GainLaw_*) noexcept {
  return typename GainLaw_::Parameters{};
}
template <typename Scalar_>
AdmittanceGains<Scalar_> default_gain_parameters(const FixedGains<Scalar_>*) noexcept {
  return paper_nominal_gains<Scalar_>();
}

// Beyond the paper: a third priority level, below eq. 6's EE and base tasks, that moves the arm within
// their null space up the gradient of its log-manipulability m (manipulability.hpp): v_0 = [0; gain
// dm/dq_m]. It steers the self-motion away from the ill-conditioned postures where a joint-torque-based
// wrench estimate is least accurate (its error is amplified by up to 1 / sigma_min of the arm's J) and
// where eq. 5 damps the EE task. gain = 0, the default, is eq. 6 as the paper has it.
template <typename Scalar_>
struct ArmConditioning {
  using Scalar = Scalar_;
  Scalar gain = Scalar(0);  // rad/s of joint speed per unit of dm/dq
  // lambda of m = 1/2 log det(J J^T + lambda^2 I): keeps the ascent bounded at a singularity, |dm/dq_i|
  // <= |dJ/dq_i| / (2 lambda), while below the Gen3's smallest singular values in the door task (0.08-0.1).
  Scalar damping = Scalar(0.02);

  bool enabled() const noexcept { return gain > Scalar(0); }

  Validation validate() const noexcept {
    if (!(gain >= Scalar(0)) || !std::isfinite(gain))
      return Validation::failure("arm_conditioning.gain", double(gain), "must be finite and >= 0");
    if (!detail::finite_positive(damping))
      return Validation::failure("arm_conditioning.damping", double(damping), "must be finite and > 0");
    return {};
  }
};

template <typename Scalar_, typename GainLaw_, int BaseRows_, int ArmJoints_ = Eigen::Dynamic>
struct ControllerConfig {
  using Scalar = Scalar_;
  // K_e of eq. 9 per task row [x, y, z, rx, ry, rz] and K_b per base-task row; Sec. 4.2 uses 40 and 20.
  Vector6<Scalar> ee_tracking_gain = Vector6<Scalar>::Constant(Scalar(40));
  Eigen::Matrix<Scalar, BaseRows_, 1> base_tracking_gain =
      Eigen::Matrix<Scalar, BaseRows_, 1>::Constant(Scalar(20));
  BaseTaskRows<BaseRows_> base_rows = leading_base_rows<BaseRows_>();
  AdaptiveDamping<Scalar> ee_damping = default_ee_damping<Scalar>();
  AdaptiveDamping<Scalar> base_damping = default_base_damping<Scalar>();
  typename GainLaw_::Parameters admittance = default_gain_parameters(static_cast<const GainLaw_*>(nullptr));
  ArmConditioning<Scalar> arm_conditioning;
  JointRangeKeeping<Scalar, ArmJoints_> joint_range;  // shares the third level with arm_conditioning
  JointPositionLimits<Scalar> joint_limits;           // hard bounds from the chain's stops; off by default
  LimitHandling limit_handling = LimitHandling::Scale;  // how v is kept within its bounds

  Validation validate() const noexcept {
    for (int i = 0; i < 6; ++i)
      if (!(ee_tracking_gain(i) > Scalar(0)) || !std::isfinite(ee_tracking_gain(i)))
        return Validation::failure("ee_tracking_gain", double(ee_tracking_gain(i)), "must be finite and > 0");
    for (int i = 0; i < BaseRows_; ++i) {
      if (!(base_tracking_gain(i) > Scalar(0)) || !std::isfinite(base_tracking_gain(i)))
        return Validation::failure("base_tracking_gain", double(base_tracking_gain(i)),
                                   "must be finite and > 0");
      if (base_rows.rows[std::size_t(i)] > 2)
        return Validation::failure("base_rows", double(base_rows.rows[std::size_t(i)]),
                                   "must index q_b = [x, y, theta] (0, 1 or 2)");
    }
    const Validation ee = ee_damping.validate("ee_damping.threshold", "ee_damping.max_damping");
    if (!ee) return ee;
    const Validation base = base_damping.validate("base_damping.threshold", "base_damping.max_damping");
    if (!base) return base;
    const Validation conditioning = arm_conditioning.validate();
    if (!conditioning) return conditioning;
    const Validation limits = joint_limits.validate();
    if (!limits) return limits;
    return joint_range.validate();
  }

  // The third level's v_0 is computed only while one of its terms is on.
  bool secondary_enabled() const noexcept { return arm_conditioning.enabled() || joint_range.enabled(); }
};

// What one cycle computed, for logging and tests.
template <typename Scalar_, int Inputs_, int BaseRows_>
struct ControllerReport {
  Vector6<Scalar_> ee_error = Vector6<Scalar_>::Zero();  // [p_c - p; e_O(q_c, q)] (eq. 8, 9), c = compliant
  Eigen::Matrix<Scalar_, BaseRows_, 1> base_error = Eigen::Matrix<Scalar_, BaseRows_, 1>::Zero();
  Twist<Scalar_> ee_task_velocity = Twist<Scalar_>::Zero();  // x'_e of eq. 9
  Eigen::Matrix<Scalar_, BaseRows_, 1> base_task_velocity = Eigen::Matrix<Scalar_, BaseRows_, 1>::Zero();
  Pose<Scalar_> compliant_pose;
  Twist<Scalar_> compliant_twist = Twist<Scalar_>::Zero();
  AdmittanceGains<Scalar_> admittance_gains;
  PrioritizedResult<Scalar_, Inputs_> resolution;  // v, damping and scaling of each level
  Scalar_ arm_log_manipulability = Scalar_(0);     // m of the arm, computed while ArmConditioning is on
};

template <typename Model_, typename GainLaw_, int BaseRows_ = 2>
class Controller {
 public:
  using Model = Model_;
  using GainLaw = GainLaw_;
  using Scalar = typename Model::Scalar;
  static constexpr int kInputs = Model::kInputs;
  static constexpr int kCoordinates = Model::kCoordinates;
  static constexpr int kBaseRows = BaseRows_;
  using Config = ControllerConfig<Scalar, GainLaw, BaseRows_, Model::kArmJoints>;
  using Report = ControllerReport<Scalar, kInputs, BaseRows_>;
  using Inputs = Eigen::Matrix<Scalar, kInputs, 1>;
  using BaseTask = Eigen::Matrix<Scalar, BaseRows_, 1>;
  using Resolution = PrioritizedResolution<Scalar, kInputs>;
  static_assert(std::is_same<Scalar, typename GainLaw::Scalar>::value,
                "model and gain law must share the Scalar");

  Controller(const Model& model, const Config& config)
      : model_(model),
        config_(config),
        admittance_(config.admittance),
        resolution_(resolution_config(model, config)),
        base_jacobian_(BaseRows_, model.inputs()),
        arm_gradient_(model.arm_joints()),
        secondary_velocity_(model.inputs()),
        lower_bounds_(-model.input_velocity_limits()),
        upper_bounds_(model.input_velocity_limits()) {
    validation_ = validate();
    require(validation_);
    command_.setZero(model.inputs());
    report_.resolution.velocity.setZero(model.inputs());
    reset(Pose<Scalar>{model_.ee_pose().translation(), Eigen::Quaternion<Scalar>(model_.ee_pose().linear())});
  }

  Validation validate() const noexcept {
    const Validation checks[] = {model_.validate(), config_.validate(),
                                 config_.joint_range.validate_for(model_.arm_joints()),
                                 config_.joint_limits.validate_for(model_.arm().lower_limits(),
                                                                   model_.arm().upper_limits()),
                                 admittance_.validate(), resolution_.validate()};
    for (const Validation& v : checks)
      if (!v) return v;
    return {};
  }

  // Restarts the admittance at rest on the given EE reference (gains back to nominal).
  void reset(const Pose<Scalar>& ee_reference) noexcept {
    admittance_.reset(ee_reference, Twist<Scalar>::Zero());
  }

  // One cycle at configuration q (coordinates) with the measured or estimated wrench f_ext (on the robot,
  // at the tool point, world axes), the EE reference pose and twist, and the base reference x_b^d and
  // its rate on the selected base rows. On a non-finite input or bad dt nothing changes and v = 0.
  template <typename DerivedQ, typename DerivedB, typename DerivedBr>
  Status step(const Eigen::MatrixBase<DerivedQ>& q, const Wrench<Scalar>& f_ext,
              const Pose<Scalar>& ee_reference, const Twist<Scalar>& ee_reference_twist,
              const Eigen::MatrixBase<DerivedB>& base_reference,
              const Eigen::MatrixBase<DerivedBr>& base_reference_rate, Scalar dt) noexcept {
    command_.setZero();
    if (!validation_) return Status::InvalidConfiguration;
    if (!(dt > Scalar(0)) || !std::isfinite(dt)) return Status::InvalidTimeStep;
    if (!q.allFinite() || !f_ext.allFinite() || !ee_reference.is_finite() ||
        !ee_reference_twist.allFinite() || !base_reference.allFinite() || !base_reference_rate.allFinite())
      return Status::NonFiniteInput;
    if (!representable(q, f_ext, ee_reference, ee_reference_twist, base_reference, base_reference_rate))
      return Status::NumericalFailure;

    Status status = model_.update(q);
    if (ok(status) && config_.joint_limits.enabled()) status = update_velocity_bounds(q, dt);
    if (ok(status)) status = admittance_.step(ee_reference, ee_reference_twist, f_ext, dt);
    if (!ok(status)) return status;

    const Pose<Scalar> ee{model_.ee_pose().translation(),
                          Eigen::Quaternion<Scalar>(model_.ee_pose().linear())};
    report_.compliant_pose = admittance_.compliant_pose();
    report_.compliant_twist = admittance_.compliant_twist();
    report_.admittance_gains = admittance_.gains();
    report_.ee_error = pose_error(report_.compliant_pose, ee);
    report_.ee_task_velocity =
        report_.compliant_twist + config_.ee_tracking_gain.cwiseProduct(report_.ee_error);

    report_.base_error =
        base_task_error(config_.base_rows, base_reference, model_.base_task_position(config_.base_rows));
    report_.base_task_velocity =
        base_reference_rate + config_.base_tracking_gain.cwiseProduct(report_.base_error);
    model_.base_task_jacobian(config_.base_rows, base_jacobian_);

    if (config_.secondary_enabled()) {
      status = update_secondary_velocity(q.tail(model_.arm_joints()));
      if (ok(status))
        status = resolution_.solve(model_.ee_jacobian(), base_jacobian_, report_.ee_task_velocity,
                                   report_.base_task_velocity, secondary_velocity_);
    } else {
      status = resolution_.solve(model_.ee_jacobian(), base_jacobian_, report_.ee_task_velocity,
                                 report_.base_task_velocity);
    }
    if (!ok(status)) return status;
    report_.resolution = resolution_.result();
    command_ = report_.resolution.velocity;
    return Status::Ok;
  }

  const Inputs& command() const noexcept { return command_; }
  const Report& report() const noexcept { return report_; }
  const Model& model() const noexcept { return model_; }
  const Config& config() const noexcept { return config_; }
  const Admittance<GainLaw>& admittance() const noexcept { return admittance_; }

 private:
  // Finite inputs whose squared norm overflows (any coefficient beyond about 1e154: a twist of 1e300,
  // a wrench or a pose far beyond anything physical) would overflow the products of the cycle (the
  // admittance's energies, eq. 9's gains, the Gram matrices of eq. 5) or pass as a huge finite task
  // velocity that the velocity limits merely clip. They are refused before anything changes.
  template <typename DerivedQ, typename DerivedB, typename DerivedBr>
  static bool representable(const Eigen::MatrixBase<DerivedQ>& q, const Wrench<Scalar>& f_ext,
                            const Pose<Scalar>& ee_reference, const Twist<Scalar>& ee_reference_twist,
                            const Eigen::MatrixBase<DerivedB>& base_reference,
                            const Eigen::MatrixBase<DerivedBr>& base_reference_rate) noexcept {
    const Scalar squares[] = {q.squaredNorm(),
                              f_ext.squaredNorm(),
                              ee_reference.position.squaredNorm(),
                              ee_reference.orientation.coeffs().squaredNorm(),
                              ee_reference_twist.squaredNorm(),
                              base_reference.squaredNorm(),
                              base_reference_rate.squaredNorm()};
    for (const Scalar square : squares)
      if (!std::isfinite(square)) return false;
    return true;
  }

  // v_0 = [0; gain dm/dq_m + the joint-range term] of ArmConditioning and JointRangeKeeping, from the
  // arm's Jacobian and joint positions q_m at this cycle's q.
  template <typename DerivedQ>
  Status update_secondary_velocity(const Eigen::MatrixBase<DerivedQ>& arm_q) noexcept {
    secondary_velocity_.setZero();
    auto arm_velocity = secondary_velocity_.tail(model_.arm_joints());
    const ArmConditioning<Scalar>& conditioning = config_.arm_conditioning;
    if (conditioning.enabled()) {
      const Status status = log_manipulability(model_.arm().jacobian(), conditioning.damping,
                                               report_.arm_log_manipulability, arm_gradient_);
      if (!ok(status)) return status;
      arm_velocity = conditioning.gain * arm_gradient_;
    }
    if (config_.joint_range.enabled()) config_.joint_range.add_velocity(arm_q, arm_velocity);
    return Status::Ok;
  }

  // The arm joints' velocity bounds of JointPositionLimits at this cycle's q, into the resolution (which
  // intersects them with the velocity limits); the wheels keep their limits alone.
  template <typename DerivedQ>
  Status update_velocity_bounds(const Eigen::MatrixBase<DerivedQ>& q, Scalar dt) noexcept {
    const Eigen::Index joints = model_.arm_joints();
    config_.joint_limits.velocity_bounds(q.tail(joints), model_.arm().lower_limits(),
                                         model_.arm().upper_limits(), dt, lower_bounds_.tail(joints),
                                         upper_bounds_.tail(joints));
    return resolution_.set_velocity_bounds(lower_bounds_, upper_bounds_);
  }

  static typename Resolution::Config resolution_config(const Model& model, const Config& config) {
    typename Resolution::Config resolution(model.inputs());
    resolution.ee_damping = config.ee_damping;
    resolution.base_damping = config.base_damping;
    resolution.velocity_limits = model.input_velocity_limits();
    resolution.limit_handling = config.limit_handling;
    return resolution;
  }

  Model model_;
  Config config_;
  Admittance<GainLaw> admittance_;
  Resolution resolution_;
  Eigen::Matrix<Scalar, BaseRows_, kInputs> base_jacobian_;
  Eigen::Matrix<Scalar, Model::kArmJoints, 1> arm_gradient_;  // dm/dq_m
  Inputs secondary_velocity_;                                 // v_0
  Inputs lower_bounds_, upper_bounds_;                        // of v, while JointPositionLimits is on
  Validation validation_;
  Inputs command_;
  Report report_;
};

}  // namespace vamm
