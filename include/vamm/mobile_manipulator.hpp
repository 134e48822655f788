#pragma once
// A wheeled mobile manipulator (Sec. 2.1): an arm (Chain) fixed on a mobile base (any base model of
// base.hpp's interface) by a mount transform. q = [q_b; q_m] with q_b = [x, y, theta] of the base in
// the world, v = [v_b; v_m] with v_b the base inputs (wheel speeds).
//
// The paper names two different matrices J_b; here they are:
//   generalized_jacobian() = J_q = [J_qb, J_m], 6 x (3 + m)   (eq. 1, without the base constraint)
//   ee_jacobian()          = J   = [J_qb G, J_m], 6 x (b + m) (eq. 1, EE task)
//   base_task_jacobian()   = [G_b, 0], n_2 x (b + m)          (eq. 3, base task; G_b = rows of G)
// Because v_b is in wheel rad/s, a minimum-norm split between base and arm weighs the base by the
// wheel radius: that is the paper's formulation, kept as it is.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "vamm/chain.hpp"
#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

// Which base coordinates (indices into q_b = [x, y, theta]) form the base task x_b of eq. 3.
template <int Rows_>
struct BaseTaskRows {
  static constexpr int kRows = Rows_;
  std::array<std::uint8_t, Rows_> rows;
};

// x, y: the base position task of Sec. 4.2 (the paper's n_2 = 2).
inline constexpr BaseTaskRows<2> kBasePositionTask{{0, 1}};
// x, y, theta: the base pose held as in the door experiment (Sec. 4.4).
inline constexpr BaseTaskRows<3> kBasePoseTask{{0, 1, 2}};

// Pose of the arm's root frame on the base: a translation (its z is the mount height) and a yaw. Also
// the planar base pose of every cycle, so it is built from one sine and cosine (transform_from_xyz_rpy
// would take three angle-axis rotations and two matrix products for the same matrix).
template <typename Scalar_>
Eigen::Transform<Scalar_, 3, Eigen::Isometry> mount_from_xyz_yaw(Scalar_ x, Scalar_ y, Scalar_ z,
                                                                 Scalar_ yaw) noexcept {
  const Scalar_ c = std::cos(yaw);
  const Scalar_ s = std::sin(yaw);
  Eigen::Transform<Scalar_, 3, Eigen::Isometry> transform =
      Eigen::Transform<Scalar_, 3, Eigen::Isometry>::Identity();
  transform.linear() << c, -s, Scalar_(0), s, c, Scalar_(0), Scalar_(0), Scalar_(0), Scalar_(1);
  transform.translation() << x, y, z;
  return transform;
}

template <typename Base_, typename Chain_>
class MobileManipulator {
 public:
  using Base = Base_;
  using Arm = Chain_;
  using Scalar = typename Chain_::Scalar;
  static_assert(std::is_same<Scalar, typename Base_::Scalar>::value,
                "base and arm must share the Scalar type");
  static_assert(Base_::kCoordinates == 3, "base coordinates are q_b = [x, y, theta]");

  static constexpr int kBaseCoordinates = 3;
  static constexpr int kBaseInputs = Base_::kInputs;
  static constexpr int kArmJoints = Chain_::kJoints;
  static constexpr bool kDynamic = kArmJoints == Eigen::Dynamic;
  static constexpr int kCoordinates = kDynamic ? Eigen::Dynamic : kBaseCoordinates + kArmJoints;
  static constexpr int kInputs = kDynamic ? Eigen::Dynamic : kBaseInputs + kArmJoints;

  using Transform = Eigen::Transform<Scalar, 3, Eigen::Isometry>;
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Coordinates = Eigen::Matrix<Scalar, kCoordinates, 1>;
  using Inputs = Eigen::Matrix<Scalar, kInputs, 1>;
  using BaseConstraint = Eigen::Matrix<Scalar, kBaseCoordinates, kBaseInputs>;
  using GeneralizedJacobian = Eigen::Matrix<Scalar, 6, kCoordinates>;
  using EeJacobian = Eigen::Matrix<Scalar, 6, kInputs>;
  template <int Rows_>
  using BaseTaskJacobian = Eigen::Matrix<Scalar, Rows_, kInputs>;

  // wheel_speed_limit bounds every base input (rad/s); infinite means no limit.
  MobileManipulator(const Base_& base, const Chain_& arm, const Transform& mount = Transform::Identity(),
                    Scalar wheel_speed_limit = std::numeric_limits<Scalar>::infinity())
      : base_(base), arm_(arm), mount_(mount), wheel_speed_limit_(wheel_speed_limit) {
    validation_ = validate();
    require(validation_);
    const int m = arm_.joints();
    q_.setZero(kBaseCoordinates + m);
    generalized_jacobian_.setZero(6, kBaseCoordinates + m);
    ee_jacobian_.setZero(6, kBaseInputs + m);
    input_limits_.setZero(kBaseInputs + m);
    input_limits_.template head<kBaseInputs>().setConstant(wheel_speed_limit_);
    input_limits_.tail(m) = arm_.velocity_limits();
    if (validation_.valid()) update(q_);
  }

  Validation validate() const noexcept {
    const Validation base_validation = base_.validate();
    if (!base_validation.valid()) return base_validation;
    const Validation arm_validation = arm_.validate();
    if (!arm_validation.valid()) return arm_validation;
    if (!mount_.matrix().allFinite()) return Validation::failure("mount", 0.0, "must be finite");
    if (!(wheel_speed_limit_ > Scalar(0)))
      return Validation::failure("wheel_speed_limit", double(wheel_speed_limit_), "must be > 0");
    return {};
  }
  bool valid() const noexcept { return validation_.valid(); }

  int coordinates() const noexcept { return kBaseCoordinates + arm_.joints(); }
  int inputs() const noexcept { return kBaseInputs + arm_.joints(); }
  int arm_joints() const noexcept { return arm_.joints(); }
  const Base_& base() const noexcept { return base_; }
  const Chain_& arm() const noexcept { return arm_; }
  const Transform& mount() const noexcept { return mount_; }
  // [wheel speed limit x b; arm joint velocity limits]: bounds on v.
  const Inputs& input_velocity_limits() const noexcept { return input_limits_; }

  // Kinematics at q = [x, y, theta, q_m]; on bad input nothing changes.
  template <typename Derived_>
  Status update(const Eigen::MatrixBase<Derived_>& q) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    eigen_assert(q.size() == coordinates());
    if (!q.allFinite()) return Status::NonFiniteInput;
    const Status arm_status = arm_.update(q.tail(arm_.joints()));
    if (!ok(arm_status)) return arm_status;
    q_ = q;
    base_pose_ = mount_from_xyz_yaw<Scalar>(q(0), q(1), Scalar(0), q(2));
    arm_root_pose_ = base_pose_ * mount_;
    ee_pose_ = arm_root_pose_ * arm_.tool_pose();
    base_constraint_ = base_.G(q.template head<kBaseCoordinates>());
    fill_generalized_jacobian();
    ee_jacobian_.template leftCols<kBaseInputs>().noalias() =
        generalized_jacobian_.template leftCols<kBaseCoordinates>().lazyProduct(base_constraint_);
    ee_jacobian_.template rightCols<kArmJoints>(arm_.joints()) =
        generalized_jacobian_.template rightCols<kArmJoints>(arm_.joints());
    return Status::Ok;
  }

  // Results of the last update (of q = 0 right after construction).
  const Coordinates& positions() const noexcept { return q_; }
  const Transform& base_pose() const noexcept { return base_pose_; }
  const Transform& arm_root_pose() const noexcept { return arm_root_pose_; }
  const Transform& ee_pose() const noexcept { return ee_pose_; }
  const BaseConstraint& base_constraint() const noexcept { return base_constraint_; }
  const GeneralizedJacobian& generalized_jacobian() const noexcept { return generalized_jacobian_; }
  const EeJacobian& ee_jacobian() const noexcept { return ee_jacobian_; }

  // x_b of eq. 3: the selected entries of q_b.
  template <int Rows_>
  Eigen::Matrix<Scalar, Rows_, 1> base_task_position(const BaseTaskRows<Rows_>& selection) const noexcept {
    Eigen::Matrix<Scalar, Rows_, 1> x_b;
    for (int r = 0; r < Rows_; ++r) x_b(r) = q_(selection.rows[std::size_t(r)]);
    return x_b;
  }

  // [G_b, 0] of eq. 3 into `out` (Rows_ x inputs()), allocation-free also for a dynamic-size arm.
  template <int Rows_, typename Derived_>
  void base_task_jacobian(const BaseTaskRows<Rows_>& selection,
                          Eigen::MatrixBase<Derived_>& jacobian) const noexcept {
    eigen_assert(jacobian.rows() == Rows_ && jacobian.cols() == inputs());
    jacobian.setZero();
    for (int r = 0; r < Rows_; ++r)
      jacobian.row(r).template head<kBaseInputs>() = base_constraint_.row(selection.rows[std::size_t(r)]);
  }

  template <int Rows_>
  BaseTaskJacobian<Rows_> base_task_jacobian(const BaseTaskRows<Rows_>& selection) const noexcept {
    BaseTaskJacobian<Rows_> jacobian(Rows_, inputs());
    base_task_jacobian(selection, jacobian);
    return jacobian;
  }

  // q' = [G(q_b) v_b; v_m]: what integrating the inputs moves (at the last update's q_b).
  template <typename DerivedV_, typename DerivedRates_>
  void coordinate_rates(const Eigen::MatrixBase<DerivedV_>& v,
                        Eigen::MatrixBase<DerivedRates_>& rates) const noexcept {
    eigen_assert(v.size() == inputs() && rates.size() == coordinates());
    rates.template head<kBaseCoordinates>().noalias() =
        base_constraint_.lazyProduct(v.template head<kBaseInputs>());
    rates.tail(arm_.joints()) = v.tail(arm_.joints());
  }

  template <typename DerivedV_>
  Coordinates coordinate_rates(const Eigen::MatrixBase<DerivedV_>& v) const noexcept {
    Coordinates rates(coordinates());
    coordinate_rates(v, rates);
    return rates;
  }

 private:
  // Base columns of J_q: x and y translate the EE, theta turns it about the world z through the base
  // origin, [e_z x (p_e - p_b); e_z]. Arm columns: the chain's Jacobian rotated into world axes.
  void fill_generalized_jacobian() noexcept {
    const Vector3 lever = ee_pose_.translation() - base_pose_.translation();
    auto base_columns = generalized_jacobian_.template leftCols<kBaseCoordinates>();
    base_columns.setZero();
    base_columns(0, 0) = Scalar(1);
    base_columns(1, 1) = Scalar(1);
    base_columns(0, 2) = -lever.y();
    base_columns(1, 2) = lever.x();
    base_columns(5, 2) = Scalar(1);
    // Read in place from the 4x4 matrix (a 3x3 copy trips GCC 12's -Warray-bounds on float packets).
    const auto rotation = arm_root_pose_.linear();
    // Blocks of compile-time size for a fixed-size arm, so that the products are unrolled.
    const int m = arm_.joints();
    generalized_jacobian_.template block<3, kArmJoints>(0, kBaseCoordinates, 3, m).noalias() =
        rotation.lazyProduct(arm_.jacobian().template topRows<3>());
    generalized_jacobian_.template block<3, kArmJoints>(3, kBaseCoordinates, 3, m).noalias() =
        rotation.lazyProduct(arm_.jacobian().template bottomRows<3>());
  }

  Base_ base_;
  Chain_ arm_;
  Transform mount_;
  Scalar wheel_speed_limit_;
  Validation validation_;
  Inputs input_limits_;
  Coordinates q_;
  Transform base_pose_ = Transform::Identity();
  Transform arm_root_pose_ = Transform::Identity();
  Transform ee_pose_ = Transform::Identity();
  BaseConstraint base_constraint_ = BaseConstraint::Zero();
  GeneralizedJacobian generalized_jacobian_;
  EeJacobian ee_jacobian_;
};

}  // namespace vamm
