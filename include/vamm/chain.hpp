#pragma once
// Serial-chain kinematics: an immutable model (joint origins, axes, limits, tool offset) plus a
// workspace preallocated at construction, so that update(q) computes the forward kinematics of every
// frame and the geometric Jacobian at the tool point without touching the heap.
//
// Conventions: all poses are in the chain's root frame. Joint i sits at frame(i-1) * origin_i and
// moves its child by a rotation about (revolute) or a translation along (prismatic) its unit axis,
// given in the joint frame as in URDF. Fixed joints are folded into the next origin or, after the last
// moving joint, into the tool offset. Jacobian rows are [v; w] of the tool point, root axes.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <vector>

#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

enum class JointType : std::uint8_t { Revolute, Prismatic };

template <typename Scalar_>
struct ChainJoint {
  using Scalar = Scalar_;
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;

  // Pose of the joint frame (at q = 0) in the previous moving frame, fixed joints before it included.
  Transform origin = Transform::Identity();
  Vector3 axis = Vector3::UnitZ();
  JointType type = JointType::Revolute;
  // Continuous joints have infinite position limits; unspecified velocity and effort limits are infinite.
  Scalar lower = -std::numeric_limits<Scalar>::infinity();
  Scalar upper = std::numeric_limits<Scalar>::infinity();
  Scalar velocity_limit = std::numeric_limits<Scalar>::infinity();
  Scalar effort_limit = std::numeric_limits<Scalar>::infinity();
};

namespace detail {

// Fixed-size chains keep everything in std::array; Eigen::Dynamic chains size std::vector once, in
// the constructor. A specialization rather than std::conditional_t: the latter names
// std::array<T_, -1> for Dynamic chains, which clang rejects.
template <typename T_, int Count_>
struct KinematicsListOf {
  using type = std::array<T_, static_cast<std::size_t>(Count_)>;
};
template <typename T_>
struct KinematicsListOf<T_, Eigen::Dynamic> {
  using type = std::vector<T_>;
};
template <typename T_, int Count_>
using KinematicsList = typename KinematicsListOf<T_, Count_>::type;

template <typename T_>
void kinematics_resize(std::vector<T_>& list, int count) {
  list.resize(static_cast<std::size_t>(count));
}
template <typename T_, std::size_t Count_>
void kinematics_resize(std::array<T_, Count_>&, int) {}

// R = Rz(yaw) Ry(pitch) Rx(roll): URDF's rpy, rotations about the fixed x, then y, then z axes.
template <typename Scalar_>
Eigen::Matrix<Scalar_, 3, 3> kinematics_rpy(Scalar_ roll, Scalar_ pitch, Scalar_ yaw) noexcept {
  using Axis = Eigen::AngleAxis<Scalar_>;
  using Vector3 = Eigen::Matrix<Scalar_, 3, 1>;
  return (Axis(yaw, Vector3::UnitZ()) * Axis(pitch, Vector3::UnitY()) * Axis(roll, Vector3::UnitX()))
      .toRotationMatrix();
}

}  // namespace detail

// A rigid transform from a translation and URDF roll-pitch-yaw angles.
template <typename Scalar_>
Eigen::Transform<Scalar_, 3, Eigen::Isometry> transform_from_xyz_rpy(Scalar_ x, Scalar_ y, Scalar_ z,
                                                                     Scalar_ roll, Scalar_ pitch,
                                                                     Scalar_ yaw) noexcept {
  Eigen::Transform<Scalar_, 3, Eigen::Isometry> transform =
      Eigen::Transform<Scalar_, 3, Eigen::Isometry>::Identity();
  transform.linear() = detail::kinematics_rpy(roll, pitch, yaw);
  transform.translation() << x, y, z;
  return transform;
}

template <typename Scalar_, int Joints_>
class Chain {
 public:
  using Scalar = Scalar_;
  static constexpr int kJoints = Joints_;
  using Joint = ChainJoint<Scalar>;
  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using JointVector = Eigen::Matrix<Scalar, Joints_, 1>;
  using Jacobian = Eigen::Matrix<Scalar, 6, Joints_>;
  using JointList = detail::KinematicsList<Joint, Joints_>;

  static_assert(Joints_ == Eigen::Dynamic || Joints_ > 0, "a chain needs at least one moving joint");

  explicit Chain(const JointList& joints, const Transform& tool_offset = Transform::Identity())
      : Chain(joints.data(), static_cast<int>(joints.size()), tool_offset) {}

  // From `count` joints; a fixed-size chain requires count == Joints_ (else the validation fails).
  Chain(const Joint* joints, int count, const Transform& tool_offset = Transform::Identity())
      : count_(Joints_ == Eigen::Dynamic ? (count > 0 ? count : 0) : Joints_), tool_offset_(tool_offset) {
    allocate();
    const int copied = count < count_ ? count : count_;
    for (int i = 0; i < copied; ++i) joints_[index(i)] = joints[i];
    validation_ = validate_input(count);
    if (validation_.valid()) normalize_axes();
    require(validation_);
    if (validation_.valid()) update(JointVector::Zero(count_));
  }

  // The same joints with another tool offset (pose of the tool in the last moving frame).
  Chain with_tool(const Transform& tool_offset) const { return Chain(joints_.data(), count_, tool_offset); }

  // The same chain with other position limits, one pair per joint (+-inf for none): soft stops inside
  // the hardware's for a task or a work cell, which JointPositionLimits then keeps. Throws vamm::Error
  // on a size other than joints() ("position_limits"), or naming the joint whose lower limit is NaN or
  // above its upper one, as the constructor does.
  template <typename DerivedLo, typename DerivedUp>
  Chain with_position_limits(const Eigen::MatrixBase<DerivedLo>& lower,
                             const Eigen::MatrixBase<DerivedUp>& upper) const {
    const bool sized = lower.size() == count_ && upper.size() == count_;
    if (!sized) {
      const Eigen::Index size = lower.size() != count_ ? lower.size() : upper.size();
      require(Validation::failure("position_limits", double(size), "need one lower and one upper per joint"));
    }
    // Without exceptions a wrong size leaves NaN limits: the chain then fails its own validation, and
    // update() answers InvalidConfiguration.
    constexpr Scalar kNaN = std::numeric_limits<Scalar>::quiet_NaN();
    JointList joints = joints_;
    for (int i = 0; i < count_; ++i) {
      joints[index(i)].lower = sized ? Scalar(lower(i)) : kNaN;
      joints[index(i)].upper = sized ? Scalar(upper(i)) : kNaN;
    }
    return Chain(joints.data(), count_, tool_offset_);
  }

  Validation validate() const noexcept { return validation_; }
  bool valid() const noexcept { return validation_.valid(); }

  int joints() const noexcept { return count_; }
  const Joint& joint(int i) const noexcept { return joints_[index(i)]; }
  const Transform& tool_offset() const noexcept { return tool_offset_; }
  const JointVector& lower_limits() const noexcept { return lower_; }
  const JointVector& upper_limits() const noexcept { return upper_; }
  const JointVector& velocity_limits() const noexcept { return velocity_; }
  const JointVector& effort_limits() const noexcept { return effort_; }

  // Forward kinematics of every frame and the tool Jacobian at q; on bad input nothing changes.
  template <typename Derived_>
  Status update(const Eigen::MatrixBase<Derived_>& q) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    eigen_assert(q.size() == count_);
    if (!q.allFinite()) return Status::NonFiniteInput;
    // The z joints' sines and cosines first: they do not depend on each other, so the processor
    // overlaps them, where inside the frame recursion each would wait for the frame before.
    // The angle is read once: a second read after the store to sin_ (which the compiler cannot prove
    // apart from q) would be another value to it, and it would no longer fuse sin and cos into sincos.
    for (int i = 0; i < count_; ++i) {
      if (!z_axis_[index(i)]) continue;
      const Scalar angle = q(i);
      sin_(i) = std::sin(angle);
      cos_(i) = std::cos(angle);
    }
    Transform pose = Transform::Identity();
    for (int i = 0; i < count_; ++i) {
      const Joint& joint = joints_[index(i)];
      // pose * origin as rotation and translation: Eigen's transform product costs more per joint.
      pose.translation() += pose.linear().lazyProduct(joint.origin.translation());
      pose.linear() = pose.linear().lazyProduct(joint.origin.linear()).eval();
      if (z_axis_[index(i)]) {
        // Revolute about the frame's own z (every Gen3 joint): R Rz(q) turns only the first two columns,
        // and the axis is the third; 12 multiply-adds instead of an axis-angle matrix and a 3x3 product.
        axes_.col(i) = pose.linear().col(2);
        const Scalar c = cos_(i);
        const Scalar s = sin_(i);
        const Vector3 x = pose.linear().col(0);
        const Vector3 y = pose.linear().col(1);
        pose.linear().col(0) = c * x + s * y;
        pose.linear().col(1) = c * y - s * x;
      } else if (joint.type == JointType::Revolute) {
        axes_.col(i).noalias() = pose.linear().lazyProduct(joint.axis);
        // Through a temporary: a lazy product must not write into one of its own operands.
        const Eigen::Matrix<Scalar, 3, 3> rotated =
            pose.linear().lazyProduct(Eigen::AngleAxis<Scalar>(q(i), joint.axis).toRotationMatrix());
        pose.linear() = rotated;
      } else {
        axes_.col(i).noalias() = pose.linear().lazyProduct(joint.axis);
        pose.translation() += axes_.col(i) * q(i);
      }
      points_.col(i) = pose.translation();
      frames_[index(i)] = pose;
    }
    tool_pose_ = pose * tool_offset_;
    positions_ = q;
    fill_jacobian();
    return Status::Ok;
  }

  // Results of the last update (of q = 0 right after construction).
  const JointVector& positions() const noexcept { return positions_; }
  const Transform& frame(int i) const noexcept { return frames_[index(i)]; }
  const Transform& tool_pose() const noexcept { return tool_pose_; }
  const Jacobian& jacobian() const noexcept { return jacobian_; }
  // World (root) axis of joint i and a point on it.
  Vector3 joint_axis(int i) const noexcept { return axes_.col(i); }
  Vector3 joint_point(int i) const noexcept { return points_.col(i); }

 private:
  static std::size_t index(int i) noexcept { return static_cast<std::size_t>(i); }

  void allocate() {
    detail::kinematics_resize(joints_, count_);
    detail::kinematics_resize(frames_, count_);
    detail::kinematics_resize(z_axis_, count_);
    for (int i = 0; i < count_; ++i) z_axis_[index(i)] = 0;
    axes_.setZero(3, count_);
    points_.setZero(3, count_);
    jacobian_.setZero(6, count_);
    positions_.setZero(count_);
    sin_.setZero(count_);
    cos_.setZero(count_);
    lower_.setZero(count_);
    upper_.setZero(count_);
    velocity_.setZero(count_);
    effort_.setZero(count_);
  }

  Validation validate_input(int count) const noexcept {
    if (count != count_ || count_ <= 0)
      return Validation::failure("joints", double(count), "wrong number of joints");
    if (!tool_offset_.matrix().allFinite()) return Validation::failure("tool_offset", 0.0, "must be finite");
    for (int i = 0; i < count_; ++i) {
      const Joint& joint = joints_[index(i)];
      const double at = double(i);
      if (!joint.origin.matrix().allFinite())
        return Validation::failure("joint index", at, "origin must be finite");
      if (!joint.axis.allFinite() || !(joint.axis.norm() > Scalar(1e-6)))
        return Validation::failure("joint index", at, "axis must be a finite, nonzero vector");
      if (std::isnan(joint.lower) || std::isnan(joint.upper) || !(joint.lower <= joint.upper))
        return Validation::failure("joint index", at, "lower position limit must be <= upper limit");
      if (!(joint.velocity_limit > Scalar(0)))
        return Validation::failure("joint index", at, "velocity limit must be > 0");
      if (!(joint.effort_limit > Scalar(0)))
        return Validation::failure("joint index", at, "effort limit must be > 0");
    }
    return {};
  }

  void normalize_axes() noexcept {
    for (int i = 0; i < count_; ++i) {
      Joint& joint = joints_[index(i)];
      joint.axis.normalize();
      z_axis_[index(i)] = joint.type == JointType::Revolute && joint.axis == Vector3::UnitZ();
      lower_(i) = joint.lower;
      upper_(i) = joint.upper;
      velocity_(i) = joint.velocity_limit;
      effort_(i) = joint.effort_limit;
    }
  }

  // Revolute column [z x (p_tool - p_i); z], prismatic column [z; 0] (geometric Jacobian).
  void fill_jacobian() noexcept {
    const Vector3 tool_point = tool_pose_.translation();
    for (int i = 0; i < count_; ++i) {
      const Vector3 axis = axes_.col(i);
      if (joints_[index(i)].type == JointType::Revolute) {
        jacobian_.template block<3, 1>(0, i) = axis.cross(tool_point - points_.col(i));
        jacobian_.template block<3, 1>(3, i) = axis;
      } else {
        jacobian_.template block<3, 1>(0, i) = axis;
        jacobian_.template block<3, 1>(3, i).setZero();
      }
    }
  }

  int count_;
  JointList joints_;
  Transform tool_offset_;
  Validation validation_;
  JointVector lower_, upper_, velocity_, effort_;
  detail::KinematicsList<Transform, Joints_> frames_;
  detail::KinematicsList<std::uint8_t, Joints_> z_axis_;  // revolute about the joint frame's exact z
  Eigen::Matrix<Scalar, 3, Joints_> axes_, points_;
  Jacobian jacobian_;
  JointVector positions_;
  JointVector sin_, cos_;  // of the revolute z joints' positions (zero for the other joints)
  Transform tool_pose_ = Transform::Identity();
};

template <int Joints_>
using Chaind = Chain<double, Joints_>;
using ChainXd = Chain<double, Eigen::Dynamic>;

}  // namespace vamm
