// Heap use inside update() is forbidden below through Eigen's runtime allocation check.
// eigen_assert must stay live in Release builds, or the allocation check below would be compiled out.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "vamm/base.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace {

using Gen3 = vamm::Chain<double, 7>;
using MecanumWmm = vamm::MobileManipulator<vamm::MecanumBased, Gen3>;

const vamm::MecanumBased kMecanum(0.0759, 0.319, 0.2755);
const Eigen::Isometry3d kMount = vamm::mount_from_xyz_yaw(0.2, -0.05, 0.35, 0.3);

// Pose difference as a world twist times dt: [dp; log(R1 R0^T)].
Eigen::Matrix<double, 6, 1> pose_delta(const Eigen::Isometry3d& from, const Eigen::Isometry3d& to) {
  const Eigen::AngleAxisd rotation(to.linear() * from.linear().transpose());
  Eigen::Matrix<double, 6, 1> delta;
  delta << to.translation() - from.translation(), rotation.axis() * rotation.angle();
  return delta;
}

// Central difference of the EE pose along the coordinate direction dq.
template <typename Wmm_>
Eigen::Matrix<double, 6, 1> ee_rate_along(Wmm_ wmm, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  const double h = 1e-6;
  REQUIRE(wmm.update(q + h * dq) == vamm::Status::Ok);
  const Eigen::Isometry3d forward = wmm.ee_pose();
  REQUIRE(wmm.update(q - h * dq) == vamm::Status::Ok);
  return pose_delta(wmm.ee_pose(), forward) / (2 * h);
}

Eigen::VectorXd random_vector(std::mt19937& rng, int size, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(size);
  for (int i = 0; i < size; ++i) v(i) = u(rng);
  return v;
}

// A user-supplied base: a cart on a rail along the world x axis driven by one wheel of radius r.
struct RailCart {
  using Scalar = double;
  static constexpr int kCoordinates = 3;
  static constexpr int kInputs = 1;
  double radius = 0.1;
  vamm::Validation validate() const noexcept { return {}; }
  template <typename Derived_>
  Eigen::Matrix<double, 3, 1> G(const Eigen::MatrixBase<Derived_>&) const noexcept {
    return Eigen::Vector3d(radius, 0, 0);
  }
  template <typename DerivedQ_, typename DerivedRates_>
  Eigen::Matrix<double, 1, 1> inputs_from_rates(
      const Eigen::MatrixBase<DerivedQ_>&, const Eigen::MatrixBase<DerivedRates_>& rates) const noexcept {
    return Eigen::Matrix<double, 1, 1>(rates(0) / radius);
  }
};

}  // namespace

TEST_CASE("the planar mount and base pose is the rpy transform with zero roll and pitch") {
  for (const double yaw : {0.0, 0.3, -2.0, 3.1}) {
    const Eigen::Isometry3d planar = vamm::mount_from_xyz_yaw(0.2, -0.05, 0.35, yaw);
    const Eigen::Isometry3d rpy = vamm::transform_from_xyz_rpy(0.2, -0.05, 0.35, 0.0, 0.0, yaw);
    CHECK(planar.matrix().isApprox(rpy.matrix(), 1e-15));
    CHECK((planar.linear().transpose() * planar.linear()).isIdentity(1e-15));
  }
}

TEST_CASE("sizes: q has 10 entries for the Gen3; v has 11 on mecanum, 9 on differential drive, 10 on omni") {
  const auto arm = vamm::gen3_chain<double>();
  STATIC_REQUIRE(MecanumWmm::kCoordinates == 10);
  STATIC_REQUIRE(MecanumWmm::kInputs == 11);
  STATIC_REQUIRE(vamm::MobileManipulator<vamm::DifferentialDriveBased, Gen3>::kInputs == 9);
  STATIC_REQUIRE(vamm::MobileManipulator<vamm::OmniBased, Gen3>::kInputs == 10);
  const vamm::MobileManipulator<vamm::DifferentialDriveBased, vamm::ChainXd> dynamic(
      vamm::DifferentialDriveBased(0.1, 0.25), vamm::ChainXd(&arm.joint(0), 7, arm.tool_offset()));
  CHECK(dynamic.coordinates() == 10);
  CHECK(dynamic.inputs() == 9);
  CHECK(dynamic.ee_jacobian().cols() == 9);
}

TEST_CASE("at the paper's q0 with the arm base at the world origin the EE is at x_e0") {
  MecanumWmm wmm(kMecanum, vamm::gen3_chain<double>());
  Eigen::Matrix<double, 10, 1> q0;
  q0 << 0, 0, 0, vamm::gen3_q0<double>();
  REQUIRE(wmm.update(q0) == vamm::Status::Ok);
  CHECK((wmm.ee_pose().translation() - Eigen::Vector3d(0.538, -0.025, 0.895)).cwiseAbs().maxCoeff() < 1e-3);
  // Moving the base to (1, 2, pi/2) carries the EE along: rotated by pi/2 about z and shifted.
  Eigen::Matrix<double, 10, 1> moved = q0;
  moved.head<3>() << 1.0, 2.0, double(EIGEN_PI) / 2;
  const Eigen::Vector3d at_origin = wmm.ee_pose().translation();
  REQUIRE(wmm.update(moved) == vamm::Status::Ok);
  const Eigen::Vector3d expected(1.0 - at_origin.y(), 2.0 + at_origin.x(), at_origin.z());
  CHECK((wmm.ee_pose().translation() - expected).norm() < 1e-12);
}

TEST_CASE("the generalized Jacobian J_q equals finite differences of the EE pose over q") {
  MecanumWmm wmm(kMecanum, vamm::gen3_chain<double>(), kMount);
  std::mt19937 rng(21);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd q = random_vector(rng, 10, 2.5);
    auto probe = wmm;
    REQUIRE(probe.update(q) == vamm::Status::Ok);
    for (int k = 0; k < 10; ++k) {
      const Eigen::Matrix<double, 6, 1> numeric = ee_rate_along(wmm, q, Eigen::VectorXd::Unit(10, k));
      CHECK((probe.generalized_jacobian().col(k) - numeric).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("J v (eq. 1) is the EE twist of the motion q' = [G v_b; v_m] the inputs produce") {
  std::mt19937 rng(8);
  SECTION("mecanum") {
    MecanumWmm wmm(kMecanum, vamm::gen3_chain<double>(), kMount);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = random_vector(rng, 10, 2.5);
      const Eigen::VectorXd v = random_vector(rng, 11, 1.0);
      auto probe = wmm;
      REQUIRE(probe.update(q) == vamm::Status::Ok);
      Eigen::VectorXd q_dot(10);
      q_dot << kMecanum.G(q.head<3>()) * v.head<4>(), v.tail<7>();  // independent of coordinate_rates
      CHECK((probe.coordinate_rates(v) - q_dot).norm() < 1e-12);
      CHECK((probe.ee_jacobian() * v - ee_rate_along(wmm, q, q_dot)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
  SECTION("differential drive: the base moves the EE only along the heading or by turning") {
    const vamm::DifferentialDriveBased base(0.1, 0.25);
    vamm::MobileManipulator<vamm::DifferentialDriveBased, Gen3> wmm(base, vamm::gen3_chain<double>(), kMount);
    const Eigen::VectorXd q = random_vector(rng, 10, 2.5);
    const Eigen::VectorXd v = random_vector(rng, 9, 1.0);
    auto probe = wmm;
    REQUIRE(probe.update(q) == vamm::Status::Ok);
    Eigen::VectorXd q_dot(10);
    q_dot << base.G(q.head<3>()) * v.head<2>(), v.tail<7>();
    CHECK((probe.ee_jacobian() * v - ee_rate_along(wmm, q, q_dot)).cwiseAbs().maxCoeff() < 1e-7);
  }
}

TEST_CASE("the base-task Jacobian of eq. 3 is [G_b, 0] and gives the rates of the selected base rows") {
  MecanumWmm wmm(kMecanum, vamm::gen3_chain<double>(), kMount);
  std::mt19937 rng(4);
  const Eigen::VectorXd q = random_vector(rng, 10, 2.0);
  const Eigen::VectorXd v = random_vector(rng, 11, 1.0);
  REQUIRE(wmm.update(q) == vamm::Status::Ok);
  const Eigen::Matrix<double, 2, 11> position_task = wmm.base_task_jacobian(vamm::kBasePositionTask);
  const Eigen::Matrix<double, 3, 11> pose_task = wmm.base_task_jacobian(vamm::kBasePoseTask);
  CHECK(position_task.rightCols<7>().isZero(0.0));
  CHECK(pose_task.rightCols<7>().isZero(0.0));
  // Finite difference of the selected q_b entries along the motion the inputs produce.
  const double h = 1e-6;
  Eigen::VectorXd q_dot(10);
  q_dot << kMecanum.G(q.head<3>()) * v.head<4>(), v.tail<7>();
  auto probe = wmm;
  REQUIRE(probe.update(q + h * q_dot) == vamm::Status::Ok);
  const Eigen::Vector3d forward = probe.base_task_position(vamm::kBasePoseTask);
  REQUIRE(probe.update(q - h * q_dot) == vamm::Status::Ok);
  const Eigen::Vector3d rate = (forward - probe.base_task_position(vamm::kBasePoseTask)) / (2 * h);
  CHECK((pose_task * v - rate).norm() < 1e-8);
  CHECK((position_task * v - rate.head<2>()).norm() < 1e-8);
  CHECK(wmm.base_task_position(vamm::kBasePositionTask) == q.head<2>());
}

TEST_CASE("any user type with the base interface composes, here a one-wheel rail cart") {
  const auto arm = vamm::gen3_chain<double>();
  vamm::MobileManipulator<RailCart, Gen3> wmm(RailCart{}, arm);
  STATIC_REQUIRE(decltype(wmm)::kInputs == 8);
  Eigen::Matrix<double, 10, 1> q = Eigen::Matrix<double, 10, 1>::Zero();
  q.tail<7>() = vamm::gen3_q0<double>();
  REQUIRE(wmm.update(q) == vamm::Status::Ok);
  // One wheel rad/s moves the whole EE 0.1 m/s along x and nothing else.
  Eigen::Matrix<double, 6, 1> expected = Eigen::Matrix<double, 6, 1>::Zero();
  expected(0) = 0.1;
  CHECK((wmm.ee_jacobian().col(0) - expected).norm() < 1e-15);
}

TEST_CASE("update allocates nothing, with a fixed-size and with a dynamic-size arm") {
  const auto arm = vamm::gen3_chain<double>();
  MecanumWmm fixed(kMecanum, arm, kMount);
  vamm::MobileManipulator<vamm::MecanumBased, vamm::ChainXd> dynamic(
      kMecanum, vamm::ChainXd(&arm.joint(0), 7, arm.tool_offset()), kMount);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(10, -1.0, 1.0);
  const Eigen::Matrix<double, 10, 1> q_fixed = q;
  Eigen::MatrixXd base_task(2, 11);
  Eigen::VectorXd rates(10);
  const Eigen::VectorXd v = Eigen::VectorXd::Ones(11);
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status fixed_status = fixed.update(q_fixed);
  const vamm::Status dynamic_status = dynamic.update(q);
  dynamic.base_task_jacobian(vamm::kBasePositionTask, base_task);
  dynamic.coordinate_rates(v, rates);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(fixed_status == vamm::Status::Ok);
  CHECK(dynamic_status == vamm::Status::Ok);
  CHECK((fixed.ee_jacobian() - dynamic.ee_jacobian()).norm() < 1e-15);
  CHECK((fixed.base_task_jacobian(vamm::kBasePositionTask) - base_task).norm() == 0.0);
}

TEST_CASE("non-finite coordinates are reported and leave the state untouched") {
  MecanumWmm wmm(kMecanum, vamm::gen3_chain<double>(), kMount);
  const Eigen::Matrix<double, 10, 1> q = Eigen::Matrix<double, 10, 1>::Constant(0.2);
  REQUIRE(wmm.update(q) == vamm::Status::Ok);
  const Eigen::Matrix<double, 6, 11> before = wmm.ee_jacobian();
  Eigen::Matrix<double, 10, 1> bad = q;
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(wmm.update(bad) == vamm::Status::NonFiniteInput);
  bad(2) = 0.0;
  bad(8) = std::numeric_limits<double>::infinity();
  CHECK(wmm.update(bad) == vamm::Status::NonFiniteInput);
  CHECK(wmm.ee_jacobian() == before);
  CHECK(wmm.positions() == q);
  CHECK(wmm.arm().positions() == q.tail<7>());
}

TEST_CASE("velocity limits of the inputs: wheel limit then the arm's joint limits") {
  MecanumWmm wmm(kMecanum, vamm::gen3_chain<double>(), kMount, 20.0);
  const Eigen::Matrix<double, 11, 1> limits = wmm.input_velocity_limits();
  CHECK(limits.head<4>() == Eigen::Vector4d::Constant(20.0));
  CHECK(limits(4) == 1.3963);
  CHECK(limits(10) == 1.2218);
  CHECK_THROWS_WITH(MecanumWmm(kMecanum, vamm::gen3_chain<double>(), kMount, 0.0),
                    Catch::Contains("wheel_speed_limit = 0"));
}

TEST_CASE("the mobile manipulator instantiates for float") {
  vamm::MobileManipulator<vamm::MecanumBase<float>, vamm::Chain<float, 7>> single(
      vamm::MecanumBase<float>(0.0759f, 0.319f, 0.2755f), vamm::gen3_chain<float>());
  MecanumWmm reference(kMecanum, vamm::gen3_chain<double>());
  const Eigen::Matrix<double, 10, 1> q = Eigen::Matrix<double, 10, 1>::LinSpaced(-1.0, 1.0);
  REQUIRE(single.update(q.cast<float>()) == vamm::Status::Ok);
  REQUIRE(reference.update(q) == vamm::Status::Ok);
  CHECK((single.ee_jacobian().cast<double>() - reference.ee_jacobian()).norm() < 1e-4);
}
