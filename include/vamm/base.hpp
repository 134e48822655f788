#pragma once
// Mobile-base constraint models (Sec. 2.1): q_b' = G(q_b) v_b with q_b = [x, y, theta] in the world
// and v_b the wheel (or drive) input speeds. Every model offers the same compile-time interface, so
// MobileManipulator and the controller take any type that provides:
//   using Scalar;  static constexpr int kCoordinates = 3;  static constexpr int kInputs;
//   Eigen::Matrix<Scalar, 3, kInputs> G(q_b) const noexcept;
//   Eigen::Matrix<Scalar, kInputs, 1> inputs_from_rates(q_b, q_b_dot) const noexcept;  // least squares
//   Validation validate() const noexcept;  bool valid() const noexcept;
// A model built from an invalid configuration (possible only under -fno-exceptions) returns zero
// matrices and zero inputs, so nothing downstream moves.
#include <Eigen/Core>
#include <cmath>

#include "vamm/error.hpp"

namespace vamm {

namespace detail {

// Rotation of the planar rates from the base frame into the world: x' = c vx - s vy, y' = s vx + c vy.
template <typename Scalar_, typename Derived_>
Eigen::Matrix<Scalar_, 3, 3> kinematics_planar_rotation(const Eigen::MatrixBase<Derived_>& q_b) noexcept {
  const Scalar_ c = std::cos(q_b(2));
  const Scalar_ s = std::sin(q_b(2));
  Eigen::Matrix<Scalar_, 3, 3> rotation;
  rotation << c, -s, 0, s, c, 0, 0, 0, 1;
  return rotation;
}

}  // namespace detail

// Four mecanum wheels: 1 front-left at (+lx, +ly), 2 front-right, 3 rear-right, 4 rear-left, roller
// angles -45, +45, -45, +45 degrees, wheel radius r (REFERENCE section 4). Holonomic: G has full row rank.
template <typename Scalar_>
class MecanumBase {
 public:
  using Scalar = Scalar_;
  static constexpr int kCoordinates = 3;
  static constexpr int kInputs = 4;
  using Coordinates = Eigen::Matrix<Scalar, kCoordinates, 1>;
  using Inputs = Eigen::Matrix<Scalar, kInputs, 1>;
  using ConstraintMatrix = Eigen::Matrix<Scalar, kCoordinates, kInputs>;

  MecanumBase(Scalar wheel_radius, Scalar half_length, Scalar half_width)
      : wheel_radius_(wheel_radius),
        half_length_(half_length),
        half_width_(half_width),
        validation_(validate()) {
    require(validation_);
  }

  Validation validate() const noexcept {
    if (!detail::finite_positive(wheel_radius_))
      return Validation::failure("wheel_radius", double(wheel_radius_), "must be finite and > 0");
    if (!std::isfinite(half_length_) || half_length_ < Scalar(0))
      return Validation::failure("half_length", double(half_length_), "must be finite and >= 0");
    if (!std::isfinite(half_width_) || half_width_ < Scalar(0))
      return Validation::failure("half_width", double(half_width_), "must be finite and >= 0");
    if (!(half_length_ + half_width_ > Scalar(0)))
      return Validation::failure("half_length + half_width", double(half_length_ + half_width_),
                                 "must be > 0 (the wheels cannot all sit at the centre)");
    return {};
  }

  bool valid() const noexcept { return validation_.valid(); }
  Scalar wheel_radius() const noexcept { return wheel_radius_; }
  Scalar half_length() const noexcept { return half_length_; }
  Scalar half_width() const noexcept { return half_width_; }

  // Body twist (vx, vy, wz) from wheel speeds: F = H^+ = (r/4) [...] (REFERENCE section 4).
  Eigen::Matrix<Scalar, 3, kInputs> body_rates_from_inputs_matrix() const noexcept {
    Eigen::Matrix<Scalar, 3, kInputs> forward;
    if (!validation_.valid()) return forward.setZero();
    const Scalar l = half_length_ + half_width_;
    forward << 1, 1, 1, 1, -1, 1, -1, 1, -1 / l, 1 / l, 1 / l, -1 / l;
    return forward * (wheel_radius_ / Scalar(4));
  }

  // Wheel speeds from the body twist (vx, vy, wz): H, whose columns are orthogonal, so H = F^+.
  Eigen::Matrix<Scalar, kInputs, 3> inputs_from_body_rates_matrix() const noexcept {
    Eigen::Matrix<Scalar, kInputs, 3> inverse;
    if (!validation_.valid()) return inverse.setZero();
    const Scalar l = half_length_ + half_width_;
    inverse << 1, -1, -l, 1, 1, l, 1, -1, l, 1, 1, -l;
    return inverse / wheel_radius_;
  }

  template <typename Derived_>
  ConstraintMatrix G(const Eigen::MatrixBase<Derived_>& q_b) const noexcept {
    return detail::kinematics_planar_rotation<Scalar>(q_b).lazyProduct(body_rates_from_inputs_matrix());
  }

  // G has full row rank, so this is its exact right inverse (minimum-norm wheel speeds).
  template <typename DerivedQ_, typename DerivedRates_>
  Inputs inputs_from_rates(const Eigen::MatrixBase<DerivedQ_>& q_b,
                           const Eigen::MatrixBase<DerivedRates_>& q_b_dot) const noexcept {
    const Coordinates body_rates =
        detail::kinematics_planar_rotation<Scalar>(q_b).transpose().lazyProduct(q_b_dot);
    return inputs_from_body_rates_matrix().lazyProduct(body_rates);
  }

 private:
  Scalar wheel_radius_;
  Scalar half_length_;
  Scalar half_width_;
  Validation validation_;
};

// Two driven wheels (left, right) of radius r at +-d from the centre line: nonholonomic, the base
// cannot move along its own y axis, so G has rank 2 and inputs_from_rates is a least-squares fit.
template <typename Scalar_>
class DifferentialDriveBase {
 public:
  using Scalar = Scalar_;
  static constexpr int kCoordinates = 3;
  static constexpr int kInputs = 2;
  using Coordinates = Eigen::Matrix<Scalar, kCoordinates, 1>;
  using Inputs = Eigen::Matrix<Scalar, kInputs, 1>;
  using ConstraintMatrix = Eigen::Matrix<Scalar, kCoordinates, kInputs>;

  DifferentialDriveBase(Scalar wheel_radius, Scalar half_track)
      : wheel_radius_(wheel_radius), half_track_(half_track), validation_(validate()) {
    require(validation_);
  }

  Validation validate() const noexcept {
    if (!detail::finite_positive(wheel_radius_))
      return Validation::failure("wheel_radius", double(wheel_radius_), "must be finite and > 0");
    if (!detail::finite_positive(half_track_))
      return Validation::failure("half_track", double(half_track_), "must be finite and > 0");
    return {};
  }

  bool valid() const noexcept { return validation_.valid(); }
  Scalar wheel_radius() const noexcept { return wheel_radius_; }
  Scalar half_track() const noexcept { return half_track_; }

  // Body twist (vx, vy, wz) from (u_left, u_right); the vy row is zero: no sideways motion.
  Eigen::Matrix<Scalar, 3, kInputs> body_rates_from_inputs_matrix() const noexcept {
    Eigen::Matrix<Scalar, 3, kInputs> forward;
    if (!validation_.valid()) return forward.setZero();
    const Scalar half_r = wheel_radius_ / Scalar(2);
    forward << half_r, half_r, 0, 0, -half_r / half_track_, half_r / half_track_;
    return forward;
  }

  // G = [[r/2 cos th, r/2 cos th], [r/2 sin th, r/2 sin th], [-r/(2d), r/(2d)]] (REFERENCE section 4).
  template <typename Derived_>
  ConstraintMatrix G(const Eigen::MatrixBase<Derived_>& q_b) const noexcept {
    return detail::kinematics_planar_rotation<Scalar>(q_b).lazyProduct(body_rates_from_inputs_matrix());
  }

  // Least squares v_b = (G^T G)^-1 G^T q_b'. G^T G does not depend on theta (the rotation is
  // orthogonal) and is a 2x2 with the closed-form inverse; it is exact for feasible rates.
  template <typename DerivedQ_, typename DerivedRates_>
  Inputs inputs_from_rates(const Eigen::MatrixBase<DerivedQ_>& q_b,
                           const Eigen::MatrixBase<DerivedRates_>& q_b_dot) const noexcept {
    const Eigen::Matrix<Scalar, 3, kInputs> forward = body_rates_from_inputs_matrix();
    if (!validation_.valid()) return Inputs::Zero();
    const Coordinates body_rates =
        detail::kinematics_planar_rotation<Scalar>(q_b).transpose().lazyProduct(q_b_dot);
    const Eigen::Matrix<Scalar, kInputs, kInputs> normal = forward.transpose().lazyProduct(forward);
    const Inputs projected = forward.transpose().lazyProduct(body_rates);
    const Scalar determinant = normal(0, 0) * normal(1, 1) - normal(0, 1) * normal(1, 0);
    return Inputs(normal(1, 1) * projected(0) - normal(0, 1) * projected(1),
                  normal(0, 0) * projected(1) - normal(1, 0) * projected(0)) /
           determinant;
  }

 private:
  Scalar wheel_radius_;
  Scalar half_track_;
  Validation validation_;
};

// A holonomic base commanded by its body twist v_b = (vx, vy, wz) in its own frame (as a typical
// omnidirectional base's velocity interface takes it): G(q_b) = blockdiag(R(theta), 1).
template <typename Scalar_>
class OmniBase {
 public:
  using Scalar = Scalar_;
  static constexpr int kCoordinates = 3;
  static constexpr int kInputs = 3;
  using Coordinates = Eigen::Matrix<Scalar, kCoordinates, 1>;
  using Inputs = Eigen::Matrix<Scalar, kInputs, 1>;
  using ConstraintMatrix = Eigen::Matrix<Scalar, kCoordinates, kInputs>;

  Validation validate() const noexcept { return {}; }
  bool valid() const noexcept { return true; }

  template <typename Derived_>
  ConstraintMatrix G(const Eigen::MatrixBase<Derived_>& q_b) const noexcept {
    return detail::kinematics_planar_rotation<Scalar>(q_b);
  }

  template <typename DerivedQ_, typename DerivedRates_>
  Inputs inputs_from_rates(const Eigen::MatrixBase<DerivedQ_>& q_b,
                           const Eigen::MatrixBase<DerivedRates_>& q_b_dot) const noexcept {
    return detail::kinematics_planar_rotation<Scalar>(q_b).transpose().lazyProduct(q_b_dot);
  }
};

using MecanumBased = MecanumBase<double>;
using DifferentialDriveBased = DifferentialDriveBase<double>;
using OmniBased = OmniBase<double>;

}  // namespace vamm
