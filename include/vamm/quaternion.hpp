#pragma once
// Unit-quaternion algebra of the paper's Sec. 3.1 (eq. 7, 8, 11, 12). At array boundaries a quaternion
// is [w, x, y, z] = {eta, eps}; inside, Eigen::Quaternion (whose coeffs() are x, y, z, w).
// Angular velocities are in world axes: q' = 1/2 [0, omega] (x) q, which is eq. 12.
#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "vamm/pose.hpp"

namespace vamm {

template <typename S>
using Quaternion = Eigen::Quaternion<S>;
template <typename S>
using Vector4 = Eigen::Matrix<S, 4, 1>;

// S(v): the skew-symmetric matrix with S(a) b = a x b.
template <typename Derived>
Eigen::Matrix<typename Derived::Scalar, 3, 3> skew(const Eigen::MatrixBase<Derived>& v) noexcept {
  using S = typename Derived::Scalar;
  Eigen::Matrix<S, 3, 3> m;
  m << S(0), -v(2), v(1), v(2), S(0), -v(0), -v(1), v(0), S(0);
  return m;
}

template <typename Derived>
Quaternion<typename Derived::Scalar> from_wxyz(const Eigen::MatrixBase<Derived>& wxyz) noexcept {
  return Quaternion<typename Derived::Scalar>(wxyz(0), wxyz(1), wxyz(2), wxyz(3));
}

template <typename S>
Vector4<S> to_wxyz(const Quaternion<S>& q) noexcept {
  return Vector4<S>(q.w(), q.x(), q.y(), q.z());
}

// Eq. 7, written out so that the composition order is the paper's: R(q1 (x) q2) = R1 R2.
template <typename S>
Quaternion<S> quat_mul(const Quaternion<S>& q1, const Quaternion<S>& q2) noexcept {
  const Vector3<S> e1 = q1.vec();
  const Vector3<S> e2 = q2.vec();
  const Vector3<S> e = q1.w() * e2 + q2.w() * e1 + e1.cross(e2);
  return Quaternion<S>(q1.w() * q2.w() - e1.dot(e2), e(0), e(1), e(2));
}

// The inverse of any non-zero quaternion; for a unit one it is the conjugate {eta, -eps} of Sec. 3.1.
template <typename S>
Quaternion<S> quat_inverse(const Quaternion<S>& q) noexcept {
  const S n2 = q.squaredNorm();
  return Quaternion<S>(q.w() / n2, -q.x() / n2, -q.y() / n2, -q.z() / n2);
}

// dQ = q_d (x) q^-1, the rotation R_d R^T, taken on the short way: q and -q are one rotation, so the
// representative with eta >= 0 (rotation angle <= pi) is returned.
template <typename S>
Quaternion<S> error_quaternion(const Quaternion<S>& q_d, const Quaternion<S>& q) noexcept {
  Quaternion<S> dq = quat_mul(q_d, quat_inverse(q));
  if (dq.w() < S(0)) dq.coeffs() = -dq.coeffs();
  return dq;
}

// Eq. 8: e_O = d_eps = eta eps_d - eta_d eps - S(eps_d) eps, sign chosen for the short way (see
// error_quaternion). To first order it is half the rotation vector of R_d R^T.
template <typename S>
Vector3<S> orientation_error(const Quaternion<S>& q_d, const Quaternion<S>& q) noexcept {
  return error_quaternion(q_d, q).vec();
}

// E(eta, eps) = eta I - S(eps) of eq. 11 and 12: eps' = 1/2 E omega.
template <typename S>
Eigen::Matrix<S, 3, 3> quat_E(const Quaternion<S>& q) noexcept {
  return q.w() * Eigen::Matrix<S, 3, 3>::Identity() - skew(q.vec());
}

// K'_O = 2 E^T(dQ) K_O of eq. 11. K'_O d_eps is the gradient, with respect to world-axes rotations,
// of the potential 2 d_eps^T K_O d_eps (= k (1 - cos theta) for isotropic k), so the spring of eq. 11
// is conservative and, for small angles, equal to the linear spring K_O theta.
template <typename S, typename Derived>
Eigen::Matrix<S, 3, 3> rotational_stiffness(const Quaternion<S>& dq,
                                            const Eigen::MatrixBase<Derived>& k_o) noexcept {
  return S(2) * quat_E(dq).transpose() * k_o;
}

// Eq. 12 as [eta', eps'] in the [w, x, y, z] order, omega in world axes.
template <typename S, typename Derived>
Vector4<S> quat_rate(const Quaternion<S>& q, const Eigen::MatrixBase<Derived>& omega) noexcept {
  Vector4<S> rate;
  rate(0) = -S(0.5) * q.vec().dot(omega);
  rate.template tail<3>() = S(0.5) * quat_E(q) * omega;
  return rate;
}

// exp of a rotation vector: the unit quaternion of angle |v| about v / |v|. Uses the series near zero
// so that small rotations keep full precision, and there needs no sine or cosine: the rotation of one
// 1 kHz admittance step is that small.
template <typename Derived>
Quaternion<typename Derived::Scalar> quat_exp(const Eigen::MatrixBase<Derived>& rotation_vector) noexcept {
  using S = typename Derived::Scalar;
  // The branch is taken on |v|^2, so that the small-angle path needs no square root at all.
  const S angle2 = rotation_vector.squaredNorm();
  if (angle2 < S(1e-8)) {  // |v| < 1e-4
    // The first terms left out, h^4 / 480 of sin(h) / 2h and h^6 / 720 of cos(h), are below 1e-19.
    // Multiplications by the constants' reciprocals (folded at compile time) rather than divisions,
    // which are slow and sit on the admittance step's serial chain; the terms they scale are small.
    const S half2 = S(0.25) * angle2;
    const Vector3<S> e = (S(0.5) - half2 * (S(1) / S(12))) * rotation_vector;
    return Quaternion<S>(S(1) - S(0.5) * half2 + half2 * half2 * (S(1) / S(24)), e(0), e(1), e(2));
  }
  const S angle = std::sqrt(angle2);
  const S half = S(0.5) * angle;
  const Vector3<S> e = (std::sin(half) / angle) * rotation_vector;
  return Quaternion<S>(std::cos(half), e(0), e(1), e(2));
}

// The rotation vector of a unit quaternion, short way (angle in [0, pi]).
template <typename S>
Vector3<S> quat_log(const Quaternion<S>& q) noexcept {
  const S sign = q.w() < S(0) ? S(-1) : S(1);
  const S s = q.vec().norm();
  const S angle = S(2) * std::atan2(s, sign * q.w());
  if (s < S(1e-8)) return S(2) * sign * q.vec();
  return (sign * angle / s) * q.vec();
}

// One step of eq. 12 with omega held over dt, integrated exactly on the sphere (q_next = exp(omega dt)
// (x) q), then renormalized against round-off: the result stays a unit quaternion for any dt.
template <typename S, typename Derived>
Quaternion<S> integrate(const Quaternion<S>& q, const Eigen::MatrixBase<Derived>& omega, S dt) noexcept {
  Quaternion<S> next = quat_mul(quat_exp((dt * omega).eval()), q);
  next.normalize();
  return next;
}

// The paper's XYZ Euler angles (Sec. 4.1): rotations about the fixed x, then y, then z axes,
// R = Rz(c) Ry(b) Rx(a).
template <typename S>
Quaternion<S> from_euler_xyz(S a, S b, S c) noexcept {
  using Axis = Eigen::AngleAxis<S>;
  return Quaternion<S>(Axis(c, Vector3<S>::UnitZ()) * Axis(b, Vector3<S>::UnitY()) *
                       Axis(a, Vector3<S>::UnitX()));
}

template <typename S>
Eigen::Matrix<S, 3, 3> to_rotation_matrix(const Quaternion<S>& q) noexcept {
  return q.normalized().toRotationMatrix();
}

// The unit quaternion of a rotation matrix, returned with eta >= 0.
template <typename Derived>
Quaternion<typename Derived::Scalar> from_rotation_matrix(const Eigen::MatrixBase<Derived>& r) noexcept {
  using S = typename Derived::Scalar;
  const Eigen::Matrix<S, 3, 3> m = r;
  Quaternion<S> q(m);
  q.normalize();
  if (q.w() < S(0)) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace vamm
