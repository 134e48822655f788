#pragma once
// End-effector wrench from joint torques (Sec. 4.1, the paper's approach; REFERENCE section 6):
//   J^T f_ext = tau_model - tau_measured,   f_ext = (J^T)^+ (tau_model - tau_measured)
// with (J^T)^+ = (J J^T + lambda^2 I)^-1 J, damped near singularities, then low-pass filtered.
//   tau_measured: the joint torques the drives deliver to the links (joint torque sensors);
//   tau_model:    the robot's model torques for the observed motion, M(q) q'' + C(q, q') q' + g(q);
//   J:            geometric Jacobian 6 x n at the tool point, world axes, rows [v; w].
// Taring: a joint torque sensor's zero offset is a constant per joint, so it is removed in joint space,
// from the residual tau_model - tau_measured, before the mapping (set_torque_offset, typically the mean
// residual() over a short rest with nothing touching the tool). Subtracting a wrench measured at one
// pose instead leaves (J^T)^+(q) b - (J^T)^+(q_tare) b of the offsets b at every other pose, and
// (J^T)^+ grows large near singularities.
// Sensitivity: a sensor reading k_j tau_j + b_j is divided by its sensitivity k_j (set_torque_sensitivity,
// from TorqueSensitivityCalibration; 1 until set) before the residual, tau_model - tau_measured ./ k, so
// the offset removed after it is b ./ k, which a tare at rest measures as before.
// The sign makes f_ext the wrench the environment exerts on the robot (DESIGN.md): a push on the tool
// along +x gives f_ext(0) > 0. The tool's weight is removed because the model torques include the tool.
// Fixed size, noexcept and allocation-free: fit for the 1 kHz loop.
#include <Eigen/Core>
#include <cmath>

#include "vamm/detail/cholesky.hpp"
#include "vamm/detail/dls.hpp"

#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename Scalar_>
struct WrenchEstimatorConfig {
  using Scalar = Scalar_;
  // Adaptive damping (Maciejewski and Klein): lambda = 0 while the smallest singular value of J is at or
  // above damping_threshold, then lambda^2 = (1 - (sigma_min / threshold)^2) max_damping^2.
  // A joint-torque error d tau reaches the estimate amplified by sigma / (sigma^2 + lambda^2), 1 / sigma
  // undamped. The 0.1 threshold caps that gain at 13.6 (near sigma_min = 0.044); a 0.04 threshold let it
  // reach 25. A Gen3 turning its wrist towards q6 = 0 while it opens a door passes sigma_min 0.06, where
  // 2 % sensitivity errors of the shoulder's torques would read as newton-metres at the tool. The price:
  // the wrench along J's weakest direction reads sigma^2 / (sigma^2 + lambda^2) of itself, 78 % at 0.06.
  Scalar damping_threshold = Scalar(0.1);
  Scalar max_damping = Scalar(0.04);
  // First-order low-pass on the wrench; 0 disables it. 20 Hz keeps the phase lag at the admittance
  // loop's few-hertz band small (under 10 degrees at 3 Hz) while attenuating torque-sensor noise.
  Scalar cutoff_hz = Scalar(20);

  Validation validate() const noexcept {
    if (!std::isfinite(damping_threshold) || damping_threshold < Scalar(0))
      return Validation::failure("damping_threshold", double(damping_threshold), "must be finite and >= 0");
    if (!std::isfinite(max_damping) || max_damping < Scalar(0))
      return Validation::failure("max_damping", double(max_damping), "must be finite and >= 0");
    if (!std::isfinite(cutoff_hz) || cutoff_hz < Scalar(0))
      return Validation::failure("cutoff_hz", double(cutoff_hz), "must be finite and >= 0 (0: no filter)");
    return {};
  }
};

template <typename Scalar_, int Joints_>
class WrenchEstimator {
  static_assert(Joints_ > 0, "WrenchEstimator needs a fixed, positive number of joints");

 public:
  using Scalar = Scalar_;
  static constexpr int kJoints = Joints_;
  using Config = WrenchEstimatorConfig<Scalar>;
  using JointVector = Eigen::Matrix<Scalar, Joints_, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, Joints_>;
  using Wrench = Eigen::Matrix<Scalar, 6, 1>;

  explicit WrenchEstimator(const Config& config = Config())
      : config_(config), validation_(config.validate()) {
    require(validation_);
    reset();
  }

  Validation validate() const noexcept { return validation_; }
  const Config& config() const noexcept { return config_; }

  // The joint torque offset subtracted from every residual; reset() keeps it: it is calibration, not
  // filter state. The estimate (raw and filtered) moves with it at once, by the change mapped at the last
  // update's Jacobian: exact for a tare taken at rest, so no filter transient follows it. NonFiniteInput
  // leaves the offset as it was.
  template <typename DerivedOffset>
  Status set_torque_offset(const Eigen::MatrixBase<DerivedOffset>& offset) noexcept {
    if (!offset.allFinite()) return Status::NonFiniteInput;
    if (!shift_estimate(JointVector(offset_ - offset))) return Status::NumericalFailure;
    offset_ = offset;
    return Status::Ok;
  }
  const JointVector& torque_offset() const noexcept { return offset_; }

  // The sensors' sensitivities k (each finite and > 0; 1 until set), divided out of the readings. reset()
  // keeps them. Like an offset, a change moves the estimate at once (the last reading, rescaled); a tare
  // taken before it is stale, as the offset it removes is b ./ k: tare again after calibrating.
  // A bad value fails the Validation, naming it, and changes nothing.
  template <typename DerivedSensitivity>
  Validation set_torque_sensitivity(const Eigen::MatrixBase<DerivedSensitivity>& sensitivity) noexcept {
    const JointVector k = sensitivity;
    for (int joint = 0; joint < kJoints; ++joint)
      if (!detail::finite_positive(k(joint)))
        return Validation::failure("torque_sensitivity", double(k(joint)), "must be finite and > 0");
    const JointVector change = measured_.cwiseQuotient(sensitivity_) - measured_.cwiseQuotient(k);
    if (!shift_estimate(change))
      return Validation::failure("torque_sensitivity", double(k.minCoeff()),
                                 "rescales the last reading to a wrench the damped (J^T)^+ cannot map");
    residual_ += change;
    sensitivity_ = k;
    return {};
  }
  const JointVector& torque_sensitivity() const noexcept { return sensitivity_; }

  // tau_model - tau_measured ./ k of the last accepted update, before the offset is removed: its mean at
  // rest with nothing touching the tool is the offset to set.
  const JointVector& residual() const noexcept { return residual_; }

  // Forget the filter state; the next update starts the filter at its own raw estimate.
  void reset() noexcept {
    raw_.setZero();
    filtered_.setZero();
    residual_.setZero();
    measured_.setZero();
    jacobian_.setZero();
    filter_started_ = false;
    sigma_min_ = Scalar(0);
    damping_ = Scalar(0);
    eigenvector_.setConstant(Scalar(1) / std::sqrt(Scalar(6)));
  }

  // One sample. On any error the estimate and the filter are left as they were.
  template <typename DerivedMeasured, typename DerivedModel, typename DerivedJacobian>
  Status update(const Eigen::MatrixBase<DerivedMeasured>& tau_measured,
                const Eigen::MatrixBase<DerivedModel>& tau_model,
                const Eigen::MatrixBase<DerivedJacobian>& jacobian, Scalar dt) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (!std::isfinite(dt) || !(dt > Scalar(0))) return Status::InvalidTimeStep;
    if (!tau_measured.allFinite() || !tau_model.allFinite() || !jacobian.allFinite())
      return Status::NonFiniteInput;

    const JointVector measured = tau_measured;
    const JointVector residual = tau_model - measured.cwiseQuotient(sensitivity_);
    const JointVector tau_external = residual - offset_;
    const Jacobian j = jacobian;
    const Eigen::Matrix<Scalar, 6, 6> gram = j.lazyProduct(j.transpose());

    Scalar sigma_min = Scalar(0);
    Eigen::Matrix<Scalar, 6, 1> eigenvector = eigenvector_;
    smallest_singular_value(gram, sigma_min, eigenvector);
    const Scalar damping2 = damping_squared(sigma_min);

    Wrench raw;
    if (!damped_wrench(j, gram, damping2, tau_external, raw) || !raw.allFinite())
      return Status::NumericalFailure;

    raw_ = raw;
    residual_ = residual;
    measured_ = measured;
    jacobian_ = j;
    filtered_ = filter_started_ ? Wrench(filtered_ + smoothing(dt) * (raw - filtered_)) : raw;
    filter_started_ = true;
    sigma_min_ = sigma_min;
    damping_ = std::sqrt(damping2);
    eigenvector_ = eigenvector;
    return Status::Ok;
  }

  // Filtered estimate of f_ext = [f; tau] at the tool point, world axes.
  const Wrench& wrench() const noexcept { return filtered_; }
  // The same before the low-pass filter.
  const Wrench& raw_wrench() const noexcept { return raw_; }
  // Smallest singular value of J and the damping lambda of the last update.
  Scalar sigma_min() const noexcept { return sigma_min_; }
  Scalar damping() const noexcept { return damping_; }

 private:
  // A change of the residual moves the estimate (raw and filtered) by its map at the last update's
  // Jacobian: exact at rest, so no filter transient follows a tare or a calibration. False if it does not
  // map (the estimate is then left as it was).
  bool shift_estimate(const JointVector& residual_change) noexcept {
    if (!filter_started_) return true;
    Wrench shift;
    if (!damped_wrench(jacobian_, jacobian_.lazyProduct(jacobian_.transpose()), damping_ * damping_,
                       residual_change, shift))
      return false;
    raw_ += shift;
    filtered_ += shift;
    return true;
  }

  // (J J^T + lambda^2 I)^-1 J tau, the damped (J^T)^+ applied to joint torques, from J's Gram matrix;
  // false if the damped Gram matrix does not factor.
  static bool damped_wrench(const Jacobian& j, const Eigen::Matrix<Scalar, 6, 6>& gram, Scalar damping2,
                            const JointVector& tau, Wrench& wrench) noexcept {
    const detail::Cholesky<Eigen::Matrix<Scalar, 6, 6>> factor(
        gram + damping2 * Eigen::Matrix<Scalar, 6, 6>::Identity());
    if (!factor.ok()) return false;
    wrench = factor.solve(j.lazyProduct(tau));
    return true;
  }

  Scalar damping_squared(Scalar sigma_min) const noexcept {
    return detail::adaptive_damping_squared(sigma_min, config_.damping_threshold, config_.max_damping);
  }

  // Exact discretization of the first-order low-pass y' = 2 pi fc (x - y) over one sample.
  Scalar smoothing(Scalar dt) const noexcept {
    if (config_.cutoff_hz == Scalar(0)) return Scalar(1);
    return Scalar(1) - std::exp(-Scalar(2) * Scalar(EIGEN_PI) * config_.cutoff_hz * dt);
  }

  // sigma_min(J)^2 = lambda_min(J J^T) by inverse iteration on the Gram matrix (a slightly shifted copy,
  // so that an exactly singular J still factors), warm-started from the previous eigenvector: the
  // configuration moves little between samples, so a few iterations suffice. No eigensolver: those
  // reference the heap even for fixed sizes.
  static void smallest_singular_value(const Eigen::Matrix<Scalar, 6, 6>& gram, Scalar& sigma_min,
                                      Eigen::Matrix<Scalar, 6, 1>& eigenvector) noexcept {
    constexpr int kIterations = 4;
    const Scalar scale = gram.trace();
    if (!(scale > Scalar(0))) {
      sigma_min = Scalar(0);
      return;
    }
    const Scalar shift = scale * Eigen::NumTraits<Scalar>::epsilon() * Scalar(16);
    const detail::Cholesky<Eigen::Matrix<Scalar, 6, 6>> factor(
        gram + shift * Eigen::Matrix<Scalar, 6, 6>::Identity());
    if (!factor.ok()) {
      sigma_min = Scalar(0);
      return;
    }
    for (int i = 0; i < kIterations; ++i) {
      const Eigen::Matrix<Scalar, 6, 1> next = factor.solve(eigenvector);
      const Scalar norm = next.norm();
      if (!(norm > Scalar(0)) || !std::isfinite(norm)) break;
      eigenvector = next / norm;
    }
    const Scalar rayleigh = eigenvector.dot(gram.lazyProduct(eigenvector));
    sigma_min = std::sqrt(rayleigh > Scalar(0) ? rayleigh : Scalar(0));
  }

  Config config_;
  Validation validation_;
  JointVector offset_ = JointVector::Zero();
  JointVector sensitivity_ = JointVector::Ones();
  JointVector residual_;
  JointVector measured_;  // tau_measured of the last accepted update, to rescale it on a calibration
  Jacobian jacobian_;  // of the last accepted update, to carry an offset change into the estimate
  Wrench raw_;
  Wrench filtered_;
  bool filter_started_ = false;
  Scalar sigma_min_ = Scalar(0);
  Scalar damping_ = Scalar(0);
  Eigen::Matrix<Scalar, 6, 1> eigenvector_;
};

}  // namespace vamm
