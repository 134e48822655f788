#pragma once
// The hinge of a door, or of any mechanism turning about a fixed vertical axis, from the path of a point
// held on it: the least-squares circle through the point's positions in the horizontal plane. A door
// estimated before contact (the paper plans its arcs from door parameters) is off by centimetres; once
// the grasped handle has swung through an arc, its path tells where the hinge really is.
//
// The fit is Kasa's: the circle x^2 + y^2 + D x + E y + F = 0 whose algebraic residual is least in the
// squares, a linear least-squares problem in (D, E, F). Its 3 x 3 normal equations are accumulated
// sample by sample, so nothing is stored and each sample costs a few dozen flops; coordinates are taken
// from the first sample, which keeps the sums well scaled. For points near the circle the algebraic
// residual is 2 r times the geometric distance, so the fit is the geometric one to first order. On short
// arcs noise biases it (a sagitta of r (1 - cos(arc / 2)), 10 mm at 20 degrees and r = 0.7 m, against
// millimetres of path noise), hence the arc, the travel and the standard error that a fit needs before
// it counts as ready.
#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "vamm/detail/cholesky.hpp"
#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename Scalar_>
struct HingeEstimatorConfig {
  using Scalar = Scalar_;
  // The arc (rad) the samples must span about the fitted centre before the fit counts as ready.
  Scalar min_arc = Scalar(0.2617993877991494);  // 15 degrees
  // The distance (m) from the first sample to the last that the fit needs as well: a held point
  // jittering in place by millimetres fits a millimetre circle of its own, spanning any arc. A door's
  // handle, 0.7 m from the hinge, travels 0.18 m over 15 degrees.
  Scalar min_travel = Scalar(0.05);
  // The centre's standard error (m) the fit must be down to as well (center_error()).
  Scalar max_center_error = Scalar(0.005);
  // A sample closer than this (m) to the last one taken is skipped, so that a point at rest, or jittering
  // in place, does not pile weight onto one spot of the arc.
  Scalar min_spacing = Scalar(0.002);

  Validation validate() const noexcept {
    if (!detail::finite_positive(min_arc) || min_arc > Scalar(EIGEN_PI))
      return Validation::failure("min_arc", double(min_arc), "must be in (0, pi] rad");
    if (!std::isfinite(min_travel) || min_travel < Scalar(0))
      return Validation::failure("min_travel", double(min_travel), "must be finite and >= 0");
    if (!detail::finite_positive(max_center_error))
      return Validation::failure("max_center_error", double(max_center_error), "must be finite and > 0");
    if (!std::isfinite(min_spacing) || min_spacing < Scalar(0))
      return Validation::failure("min_spacing", double(min_spacing), "must be finite and >= 0");
    return {};
  }
};

template <typename Scalar_>
class HingeEstimator {
 public:
  using Scalar = Scalar_;
  using Config = HingeEstimatorConfig<Scalar>;
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  explicit HingeEstimator(const Config& config = Config()) : config_(config), validation_(config.validate()) {
    require(validation_);
    reset();
  }

  void reset() noexcept {
    normal_.setZero();
    rhs_.setZero();
    sum_b2_ = Scalar(0);
    samples_ = 0;
    first_.setZero();
    last_.setZero();
    fitted_ = false;
    center_.setZero();
    radius_ = arc_ = rms_distance_ = Scalar(0);
    center_error_ = std::numeric_limits<Scalar>::infinity();
  }

  // One position of the held point (world x, y). A sample within min_spacing of the last one taken is
  // skipped (Ok). On a non-finite point nothing changes.
  template <typename Derived>
  Status add(const Eigen::MatrixBase<Derived>& point) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (!point.allFinite()) return Status::NonFiniteInput;
    const Vector2 p = point;
    if (samples_ == 0) first_ = p;
    else if ((p - last_).norm() < config_.min_spacing) return Status::Ok;
    accumulate(p - first_);  // coordinates from the first sample
    last_ = p;
    ++samples_;
    fit();
    return Status::Ok;
  }

  // The fit spans at least min_arc about a well-defined centre (three or more samples, off a line), the
  // last sample lies at least min_travel from the first, and the centre's standard error is down to
  // max_center_error.
  bool ready() const noexcept {
    return fitted_ && arc_ >= config_.min_arc && (last_ - first_).norm() >= config_.min_travel &&
           center_error_ <= config_.max_center_error;
  }
  // The fitted centre (the hinge axis, world x, y), the radius and the arc from the first sample to the
  // last about it (rad); zero until three samples off a line are in.
  const Vector2& center() const noexcept { return center_; }
  Scalar radius() const noexcept { return radius_; }
  Scalar arc() const noexcept { return arc_; }
  // The RMS distance of the samples from the fitted circle, to first order (the algebraic residual over
  // 2 r): a measure of how well one circle explains the path. Computed from the sums, it resolves
  // distances down to about sqrt(epsilon) r (1e-8 m in double).
  Scalar rms_distance() const noexcept { return rms_distance_; }
  // The centre's standard error (m, both axes together): the least-squares covariance s^2 N^-1 of
  // (D, E, F), s^2 the residual variance, through centre = -(D, E) / 2. It treats the residual as
  // independent noise; a path that leaves the circle systematically (the handle moving on the door, not
  // only with it) is off by more than it says. Infinite until four samples fit. From the same sums as
  // rms_distance, it shares its resolution: in float, about sqrt(epsilon) r = 0.2 mm at r = 0.7 m.
  Scalar center_error() const noexcept { return center_error_; }
  int samples() const noexcept { return samples_; }
  const Config& config() const noexcept { return config_; }

 private:
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  // One row [x, y, 1] (D, E, F)^T = -(x^2 + y^2) of the least-squares problem, into its normal equations.
  void accumulate(const Vector2& d) noexcept {
    const Vector3 row(d.x(), d.y(), Scalar(1));
    const Scalar b = -d.squaredNorm();
    normal_.noalias() += row * row.transpose();
    rhs_ += b * row;
    sum_b2_ += b * b;
  }

  void fit() noexcept {
    fitted_ = false;
    if (samples_ < 3) return;
    if (!off_a_line()) return;
    const detail::Cholesky<Matrix3> factor(normal_);
    if (!factor.ok()) return;
    const Vector3 theta = factor.solve(rhs_);
    const Vector2 center = Scalar(-0.5) * theta.template head<2>();
    const Scalar radius2 = center.squaredNorm() - theta(2);
    if (!theta.allFinite() || !(radius2 > Scalar(0))) return;
    center_ = first_ + center;
    radius_ = std::sqrt(radius2);
    const Vector2 from = first_ - center_, to = last_ - center_;
    arc_ = std::abs(std::atan2(from.x() * to.y() - from.y() * to.x(), from.dot(to)));
    // sum (row theta - b)^2 = theta^T N theta - 2 theta^T rhs + sum b^2, without the samples.
    const Scalar squares =
        std::fmax(theta.dot(normal_ * theta) - Scalar(2) * theta.dot(rhs_) + sum_b2_, Scalar(0));
    rms_distance_ = std::sqrt(squares / Scalar(samples_)) / (Scalar(2) * radius_);
    center_error_ = std::numeric_limits<Scalar>::infinity();
    if (samples_ > 3) {
      const Scalar variance = squares / Scalar(samples_ - 3);
      const Scalar d_variance = factor.solve(Vector3::UnitX())(0);  // diagonal of N^-1
      const Scalar e_variance = factor.solve(Vector3::UnitY())(1);
      center_error_ = Scalar(0.5) * std::sqrt(variance * (d_variance + e_variance));
    }
    fitted_ = true;
  }

  // The samples' spread about their mean, the covariance C, has a smallest eigenvalue well above
  // rounding: det C / trace(C)^2, about lambda_min / lambda_max, above 1e-6 (the samples leave a line
  // by more than a thousandth of their extent along it). A 2 degree arc gives 2e-5, 15 degrees 1e-3;
  // points on a line give rounding, about 1e-16 in double and 1e-7 in float, and no circle.
  bool off_a_line() const noexcept {
    const Scalar n = normal_(2, 2);
    const Vector2 mean = normal_.template block<2, 1>(0, 2) / n;
    const Eigen::Matrix<Scalar, 2, 2> covariance =
        normal_.template block<2, 2>(0, 0) / n - mean * mean.transpose();
    const Scalar trace = covariance.trace();
    const Scalar determinant = covariance(0, 0) * covariance(1, 1) - covariance(0, 1) * covariance(1, 0);
    return trace > Scalar(0) && determinant > Scalar(1e-6) * trace * trace;
  }

  Config config_;
  Validation validation_;
  Matrix3 normal_;
  Vector3 rhs_;
  Scalar sum_b2_ = Scalar(0);
  int samples_ = 0;
  Vector2 first_, last_, center_;
  bool fitted_ = false;
  Scalar radius_ = Scalar(0), arc_ = Scalar(0), rms_distance_ = Scalar(0);
  Scalar center_error_ = std::numeric_limits<Scalar>::infinity();
};

}  // namespace vamm
