#pragma once
// The 6-DoF admittance of eq. 10 (translation) and eq. 11 (rotation), decoupled, over a gain law
// (vamm/gains.hpp). Sign convention: f_ext is the
// wrench the environment exerts on the robot at the tool point, in world axes, and the compliant
// frame yields along it,
//   M (p_c'' - p_r'') + B (p_c' - p_r') + K (p_c - p_r) = f - f_d,
//   M_O d_omega' + B_O d_omega + K'_O d_eps = tau - tau_d,   K'_O = 2 E^T(dQ) K_O,
// with dQ = q_c (x) q_r^-1 and d_omega its world-axes angular velocity. The paper writes eq. 10 and 11
// with e = reference - compliant, i.e. as the wrench the robot applies; the dynamics are the same.
//
// Discretization: the trapezoidal rule (implicit midpoint) on the offset state, with the gains of the
// step held. It is A-stable, so any dt is stable for any M > 0, B > 0, K >= 0 (the paper's gains at
// 1 kHz and at 100 Hz, and the variable law's M = 50, B = 100 as well), it keeps the undamped
// frequency's amplitude, and it balances energy exactly: V_{k+1} - V_k = dt vbar^T (f - B vbar) with
// vbar the mean velocity of the step, which is what makes the energy tank's accounting exact.
// Explicit or semi-implicit Euler would need dt B / M < 2 and add or remove energy at every step.
// The rotational spring is nonlinear; it is evaluated at the step's midpoint orientation by a fixed
// number of corrections, each linearly implicit in K_O (exact for small angles).
#include <cmath>
#include <limits>

#include "vamm/admittance_state.hpp"
#include "vamm/error.hpp"
#include "vamm/gains.hpp"
#include "vamm/lyapunov_monitor.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename GainLaw_>
class Admittance {
 public:
  using GainLaw = GainLaw_;
  using Scalar = typename GainLaw::Scalar;
  using Parameters = typename GainLaw::Parameters;
  static constexpr int kRotationalCorrections = 3;

  explicit Admittance(const Parameters& parameters, const Pose<Scalar>& initial = Pose<Scalar>::identity())
      : law_(parameters) {
    validation_ = validate();
    require(validation_);
    reset(initial, Twist<Scalar>::Zero());
  }

  Validation validate() const noexcept { return law_.validate(); }

  // The compliant frame starts at rest relative to the reference, with the given pose and twist taken
  // as the reference. Resets the gain law (gains back to nominal, tank to its initial energy).
  void reset(const Pose<Scalar>& pose, const Twist<Scalar>& twist) noexcept {
    reset(pose, twist, AdmittanceError<Scalar>{});
  }

  // Starts with a given offset from the reference (as in an interrupted run).
  void reset(const Pose<Scalar>& reference, const Twist<Scalar>& reference_twist,
             const AdmittanceError<Scalar>& error) noexcept {
    law_.reset();
    error_ = error;
    error_.orientation.normalize();
    compose(reference, reference_twist);
    monitor_.reset(storage(law_.gains(), error_));
  }

  // f_d of eq. 10 and 11, zero by default as in Sec. 4.3.
  Status set_desired_wrench(const Wrench<Scalar>& desired) noexcept {
    if (!desired.allFinite()) return Status::NonFiniteInput;
    desired_wrench_ = desired;
    return Status::Ok;
  }

  Status step(const Pose<Scalar>& reference, const Twist<Scalar>& reference_twist,
              const Wrench<Scalar>& f_ext, Scalar dt) noexcept {
    const Status checked = check_inputs(reference, reference_twist, f_ext, dt);
    if (checked != Status::Ok) {
      twist_.setZero();
      return checked;
    }
    const Wrench<Scalar> drive = f_ext - desired_wrench_;
    const GainLaw law_before = law_;
    const AdmittanceError<Scalar> error_before = error_;
    const AdmittanceGains<Scalar> before = law_.gains();
    law_.adapt(drive, error_, dt);
    const AdmittanceGains<Scalar>& gains = law_.gains();

    LyapunovSample<Scalar> energies;
    energies.gain_variation_energy = storage(gains, error_) - storage(before, error_);
    const Vector6<Scalar> mean_velocity = advance(gains, drive, dt);
    energies.dissipated_energy =
        dt * (detail::weighted_square(mean_velocity.template head<3>(), gains.translational.damping) +
              detail::weighted_square(mean_velocity.template tail<3>(), gains.rotational.damping));
    energies.port_energy = dt * mean_velocity.dot(drive);
    // A finite but enormous input (a torque of 1e300 N m) overflows the state: refuse the step and
    // restore what adapt() and advance() changed, so that no non-finite pose or twist is ever commanded.
    if (!error_.position.allFinite() || !error_.twist.allFinite() ||
        !error_.orientation.coeffs().allFinite() || !std::isfinite(energies.dissipated_energy) ||
        !std::isfinite(energies.port_energy)) {
      law_ = law_before;
      error_ = error_before;
      twist_.setZero();
      return Status::NumericalFailure;
    }
    law_.absorb_dissipation(energies.dissipated_energy);
    energies.storage = storage(gains, error_);
    const Eigen::Matrix<Scalar, 2, 1> b_min(law_.minimum_damping(0), law_.minimum_damping(1));
    monitor_.record(before, gains, law_.gamma(), b_min, dt, energies);

    compose(reference, reference_twist);
    return Status::Ok;
  }

  const Pose<Scalar>& compliant_pose() const noexcept { return pose_; }
  // Zero after a failed step (the commanded twist), otherwise the compliant frame's twist.
  const Twist<Scalar>& compliant_twist() const noexcept { return twist_; }
  const AdmittanceError<Scalar>& error() const noexcept { return error_; }
  const AdmittanceGains<Scalar>& gains() const noexcept { return law_.gains(); }
  const GainLaw& gain_law() const noexcept { return law_; }
  const LyapunovMonitor<Scalar>& monitor() const noexcept { return monitor_; }
  const Wrench<Scalar>& desired_wrench() const noexcept { return desired_wrench_; }

 private:
  Status check_inputs(const Pose<Scalar>& reference, const Twist<Scalar>& reference_twist,
                      const Wrench<Scalar>& f_ext, Scalar dt) const noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (!(dt > Scalar(0)) || !std::isfinite(dt)) return Status::InvalidTimeStep;
    if (!reference.is_finite() || !reference_twist.allFinite() || !f_ext.allFinite())
      return Status::NonFiniteInput;
    // The reference quaternion is normalized below: a squared norm that overflows (a component of
    // 1e300) or underflows to a subnormal would turn it into zeros or rounding noise.
    const Scalar norm2 = reference.orientation.squaredNorm();
    if (!(norm2 >= std::numeric_limits<Scalar>::min()) || !std::isfinite(norm2))
      return Status::NonFiniteInput;
    return Status::Ok;
  }

  // Advances the offset state by one trapezoidal step and returns the step's mean velocity.
  Vector6<Scalar> advance(const AdmittanceGains<Scalar>& g, const Wrench<Scalar>& drive, Scalar dt) noexcept {
    Vector6<Scalar> mean;
    const Scalar half_dt = Scalar(0.5) * dt;

    // Per axis: M (v1 - v0) / dt + B vbar + K (e0 + dt vbar / 2) = f, with e1 = e0 + dt vbar.
    const ImpedanceGains<Scalar>& t = g.translational;
    const Vector3<Scalar> v0 = error_.twist.template head<3>();
    const Scalar two_over_dt = Scalar(2) / dt;
    const Vector3<Scalar> denominator = two_over_dt * t.mass + t.damping + half_dt * t.stiffness;
    mean.template head<3>() = (drive.template head<3>() - t.stiffness.cwiseProduct(error_.position) +
                               two_over_dt * t.mass.cwiseProduct(v0))
                                  .cwiseQuotient(denominator);

    // The same with the spring of eq. 11 taken at the midpoint orientation exp(dt vbar / 2) (x) dQ0;
    // K_O dt / 2 is its linearization, so the first pass is the linear trapezoid and the corrections
    // converge to the midpoint rule.
    const ImpedanceGains<Scalar>& r = g.rotational;
    const Vector3<Scalar> w0 = error_.twist.template tail<3>();
    const Quaternion<Scalar> dq0 = error_.orientation;
    // Each pass divides by the same denominator: its reciprocal once keeps the divisions, the slowest
    // operations of the step, out of the passes' serial chain.
    const Vector3<Scalar> rotational_reciprocal =
        (two_over_dt * r.mass + r.damping + half_dt * r.stiffness).cwiseInverse();
    const Vector3<Scalar> known = drive.template tail<3>() + two_over_dt * r.mass.cwiseProduct(w0);
    Vector3<Scalar> w_mean = Vector3<Scalar>::Zero();
    Quaternion<Scalar> midpoint = dq0;  // exp(0) (x) dQ0, exactly: the first pass
    for (int pass = 0; pass < kRotationalCorrections; ++pass) {
      const Vector3<Scalar> spring =
          Scalar(2) * quat_E(midpoint).transpose() * r.stiffness.cwiseProduct(midpoint.vec());  // eq. 11
      w_mean =
          (known - spring + half_dt * r.stiffness.cwiseProduct(w_mean)).cwiseProduct(rotational_reciprocal);
      if (pass + 1 < kRotationalCorrections) midpoint = quat_mul(quat_exp((half_dt * w_mean).eval()), dq0);
    }
    mean.template tail<3>() = w_mean;

    error_.position += dt * mean.template head<3>();
    error_.orientation = integrate(dq0, w_mean, dt);
    error_.twist = Scalar(2) * mean - error_.twist;
    return mean;
  }

  // p_c = p_r + e, q_c = dQ (x) q_r; the compliant frame's angular velocity is that of dQ (x) q_r,
  // d_omega + R(dQ) omega_r, which is omega_r + d_omega to first order.
  void compose(const Pose<Scalar>& reference, const Twist<Scalar>& reference_twist) noexcept {
    const Quaternion<Scalar> q_r = reference.orientation.normalized();
    pose_.position = reference.position + error_.position;
    pose_.orientation = quat_mul(error_.orientation, q_r);
    pose_.orientation.normalize();
    twist_.template head<3>() = reference_twist.template head<3>() + error_.twist.template head<3>();
    twist_.template tail<3>() = error_.orientation._transformVector(reference_twist.template tail<3>()) +
                                error_.twist.template tail<3>();
  }

  GainLaw law_;
  Validation validation_;
  AdmittanceError<Scalar> error_;
  Pose<Scalar> pose_;
  Twist<Scalar> twist_ = Twist<Scalar>::Zero();
  Wrench<Scalar> desired_wrench_ = Wrench<Scalar>::Zero();
  LyapunovMonitor<Scalar> monitor_;
};

template <typename S>
using FixedAdmittance = Admittance<FixedGains<S>>;
template <typename S>
using VariableAdmittance = Admittance<VariableGains<S>>;
template <typename S>
using EnergyTankAdmittance = Admittance<EnergyTankGains<S>>;

}  // namespace vamm
