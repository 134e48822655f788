#pragma once
// What the admittance (eq. 10, 11) and its gain laws share: the diagonal gains, the state of the
// compliant frame relative to the reference, and the storage V of eq. 19.
#include <cmath>

#include "vamm/error.hpp"
#include "vamm/pose.hpp"
#include "vamm/quaternion.hpp"

namespace vamm {

// Diagonal M, B, K of one 3-DoF part (the paper's gains are all diagonal, eq. 16 is element-wise).
template <typename Scalar_>
struct ImpedanceGains {
  using Scalar = Scalar_;
  Vector3<Scalar> mass = Vector3<Scalar>::Ones();
  Vector3<Scalar> damping = Vector3<Scalar>::Ones();
  Vector3<Scalar> stiffness = Vector3<Scalar>::Zero();
};

template <typename Scalar_>
struct AdmittanceGains {
  using Scalar = Scalar_;
  ImpedanceGains<Scalar> translational;
  ImpedanceGains<Scalar> rotational;
};

// The compliant frame relative to the reference: position offset e = p_c - p_r, orientation offset
// dQ = q_c (x) q_r^-1 (eq. 8 with the compliant pose in the role of q_d) and the twist of the offset,
// [e'; d_omega] with d_omega the world-axes angular velocity of dQ. Eq. 10 and 11 are written in this
// state, so the reference acceleration of eq. 10 never has to be differentiated numerically.
template <typename Scalar_>
struct AdmittanceError {
  using Scalar = Scalar_;
  Vector3<Scalar> position = Vector3<Scalar>::Zero();
  Quaternion<Scalar> orientation = Quaternion<Scalar>::Identity();
  Vector6<Scalar> twist = Vector6<Scalar>::Zero();
};

namespace detail {

template <typename D1, typename D2>
typename D1::Scalar weighted_square(const Eigen::MatrixBase<D1>& v,
                                    const Eigen::MatrixBase<D2>& weights) noexcept {
  return v.cwiseProduct(weights).dot(v);
}

template <typename S>
Validation validate_part(const ImpedanceGains<S>& g, const char* mass_field, const char* damping_field,
                         const char* stiffness_field) noexcept {
  for (int i = 0; i < 3; ++i) {
    if (!(g.mass(i) > S(0)) || !std::isfinite(g.mass(i)))
      return Validation::failure(mass_field, double(g.mass(i)),
                                 "must be finite and > 0 (M positive definite)");
    if (!(g.damping(i) > S(0)) || !std::isfinite(g.damping(i)))
      return Validation::failure(damping_field, double(g.damping(i)), "must be finite and > 0");
    if (!(g.stiffness(i) >= S(0)) || !std::isfinite(g.stiffness(i)))
      return Validation::failure(stiffness_field, double(g.stiffness(i)), "must be finite and >= 0");
  }
  return Validation{};
}

}  // namespace detail

template <typename S>
Validation validate(const AdmittanceGains<S>& g) noexcept {
  const Validation t = detail::validate_part(g.translational, "translational.mass", "translational.damping",
                                             "translational.stiffness");
  if (!t) return t;
  return detail::validate_part(g.rotational, "rotational.mass", "rotational.damping", "rotational.stiffness");
}

// V of eq. 19 over both parts. The rotational potential is 2 d_eps^T K_O d_eps, whose gradient is the
// spring K'_O d_eps of eq. 11 (it equals 1/2 theta^T K_O theta for small angles).
template <typename S>
S storage(const AdmittanceGains<S>& g, const AdmittanceError<S>& e) noexcept {
  const auto linear = e.twist.template head<3>();
  const auto angular = e.twist.template tail<3>();
  const Vector3<S> eps = e.orientation.vec();
  return S(0.5) * (detail::weighted_square(linear, g.translational.mass) +
                   detail::weighted_square(e.position, g.translational.stiffness) +
                   detail::weighted_square(angular, g.rotational.mass)) +
         S(2) * detail::weighted_square(eps, g.rotational.stiffness);
}

}  // namespace vamm
