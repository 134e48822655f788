// Heap use inside update() is forbidden below through Eigen's runtime allocation check.
// eigen_assert must stay live in Release builds, or the allocation check below would be compiled out.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>

#include "vamm/chain.hpp"
#include "vamm/gen3.hpp"

namespace {

using Transform = Eigen::Isometry3d;

// Twist of the tool from a finite difference of two poses: [dp; log(R1 R0^T)] / (2h), world axes.
template <typename Chain_>
Eigen::Matrix<double, 6, Eigen::Dynamic> finite_difference_jacobian(Chain_ chain, const Eigen::VectorXd& q) {
  const double h = 1e-6;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian(6, q.size());
  for (int i = 0; i < q.size(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus(i) += h;
    minus(i) -= h;
    REQUIRE(chain.update(plus) == vamm::Status::Ok);
    const Transform forward = chain.tool_pose();
    REQUIRE(chain.update(minus) == vamm::Status::Ok);
    const Transform backward = chain.tool_pose();
    const Eigen::AngleAxisd rotation(forward.linear() * backward.linear().transpose());
    jacobian.col(i).head<3>() = (forward.translation() - backward.translation()) / (2 * h);
    jacobian.col(i).tail<3>() = rotation.axis() * rotation.angle() / (2 * h);
  }
  return jacobian;
}

// A chain of random origins and axes, mixing revolute and prismatic joints.
vamm::ChainXd random_chain(std::mt19937& rng, int joints) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<vamm::ChainJoint<double>> list(static_cast<std::size_t>(joints));
  for (std::size_t i = 0; i < list.size(); ++i) {
    list[i].origin = vamm::transform_from_xyz_rpy(u(rng), u(rng), u(rng), 3 * u(rng), 3 * u(rng), 3 * u(rng));
    list[i].axis = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 2.0;  // normalized by the chain
    list[i].type = i % 3 == 1 ? vamm::JointType::Prismatic : vamm::JointType::Revolute;
  }
  return vamm::ChainXd(list, vamm::transform_from_xyz_rpy(0.1, -0.2, 0.3, 0.4, 0.5, 0.6));
}

}  // namespace

TEST_CASE("Gen3 at the paper's q0 puts the tool point at (0.538, -0.025, 0.895) m, tool z along +x") {
  auto chain = vamm::gen3_chain<double>();
  REQUIRE(chain.update(vamm::gen3_q0<double>()) == vamm::Status::Ok);
  const Eigen::Vector3d p = chain.tool_pose().translation();
  INFO("tool point " << p.transpose());
  CHECK(p.x() == Approx(0.538).margin(1e-3));   // one unit of the printed last digit (0.5385 here)
  CHECK(p.y() == Approx(-0.025).margin(5e-4));  // the paper prints -0.0246, the model gives -0.02485
  CHECK(p.z() == Approx(0.895).margin(1e-3));
  // XYZ Euler [-pi/2, pi/2, -pi/2] (Sec. 4.1): R = [[0,0,1],[0,1,0],[-1,0,0]].
  Eigen::Matrix3d expected;
  expected << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  CHECK((chain.tool_pose().linear() - expected).norm() < 1e-9);
}

TEST_CASE("Gen3 at q = 0 is the straight-up arm of the public description") {
  auto chain = vamm::gen3_chain<double>(0.0);
  REQUIRE(chain.update(Eigen::Matrix<double, 7, 1>::Zero()) == vamm::Status::Ok);
  // Straight up: the height is the sum of the link lengths along the chain.
  const double height = 0.15643 + 0.12838 + 0.21038 + 0.21038 + 0.20843 + 0.10593 + 0.10593 + 0.061525;
  CHECK(chain.tool_pose().translation().z() == Approx(height).margin(1e-12));
  CHECK(std::abs(chain.tool_pose().translation().x()) < 1e-12);
}

TEST_CASE("the Jacobian equals finite differences of forward kinematics at random q") {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  SECTION("Gen3, fixed size") {
    const auto chain = vamm::gen3_chain<double>();
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(7);
      for (int i = 0; i < 7; ++i) q(i) = angle(rng);
      auto copy = chain;
      REQUIRE(copy.update(q) == vamm::Status::Ok);
      const Eigen::Matrix<double, 6, 7> analytic = copy.jacobian();
      CHECK((analytic - finite_difference_jacobian(chain, q)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
  SECTION("random revolute and prismatic chain, dynamic size") {
    for (int trial = 0; trial < 10; ++trial) {
      auto chain = random_chain(rng, 6);
      Eigen::VectorXd q(6);
      for (int i = 0; i < 6; ++i) q(i) = angle(rng);
      REQUIRE(chain.update(q) == vamm::Status::Ok);
      const Eigen::MatrixXd analytic = chain.jacobian();
      CHECK((analytic - finite_difference_jacobian(chain, q)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("every frame is the product of the joint transforms (independent composition)") {
  std::mt19937 rng(5);
  auto chain = random_chain(rng, 5);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(5, -1.0, 1.5);
  REQUIRE(chain.update(q) == vamm::Status::Ok);
  Transform expected = Transform::Identity();
  for (int i = 0; i < 5; ++i) {
    const auto& joint = chain.joint(i);
    Transform motion = Transform::Identity();
    if (joint.type == vamm::JointType::Revolute)
      motion.rotate(Eigen::AngleAxisd(q(i), joint.axis));
    else
      motion.translate(joint.axis * q(i));
    expected = expected * joint.origin * motion;
    CHECK((chain.frame(i).matrix() - expected.matrix()).norm() < 1e-12);
  }
  CHECK((chain.tool_pose().matrix() - (expected * chain.tool_offset()).matrix()).norm() < 1e-12);
}

TEST_CASE("update allocates nothing, also for a dynamic-size chain") {
  std::mt19937 rng(9);
  auto dynamic = random_chain(rng, 7);
  auto fixed = vamm::gen3_chain<double>();
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  const Eigen::Matrix<double, 7, 1> q_fixed = q;
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status dynamic_status = dynamic.update(q);
  const vamm::Status fixed_status = fixed.update(q_fixed);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(dynamic_status == vamm::Status::Ok);
  CHECK(fixed_status == vamm::Status::Ok);
}

TEST_CASE("non-finite joint positions are reported and leave the state untouched") {
  auto chain = vamm::gen3_chain<double>();
  REQUIRE(chain.update(vamm::gen3_q0<double>()) == vamm::Status::Ok);
  const Eigen::Matrix4d pose_before = chain.tool_pose().matrix();
  const Eigen::Matrix<double, 6, 7> jacobian_before = chain.jacobian();
  Eigen::Matrix<double, 7, 1> bad = Eigen::Matrix<double, 7, 1>::Zero();
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  CHECK(chain.update(bad) == vamm::Status::NonFiniteInput);
  bad(3) = std::numeric_limits<double>::infinity();
  CHECK(chain.update(bad) == vamm::Status::NonFiniteInput);
  CHECK(chain.tool_pose().matrix() == pose_before);
  CHECK(chain.jacobian() == jacobian_before);
  CHECK(chain.positions() == vamm::gen3_q0<double>());
}

TEST_CASE("limits are kept in the model") {
  const auto chain = vamm::gen3_chain<double>();
  CHECK(chain.velocity_limits()(0) == 1.3963);
  CHECK(chain.velocity_limits()(6) == 1.2218);
  CHECK(chain.effort_limits()(4) == 9.0);
  CHECK(chain.upper_limits()(1) == 2.41);
  CHECK(chain.lower_limits()(3) == -2.66);
  CHECK(std::isinf(chain.upper_limits()(0)));
}

TEST_CASE("a dynamic-size chain from the same joints gives the same numbers as the fixed one") {
  const auto fixed = vamm::gen3_chain<double>();
  vamm::ChainXd dynamic(&fixed.joint(0), fixed.joints(), fixed.tool_offset());
  auto a = fixed;
  const Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::LinSpaced(-1.0, 1.0);
  REQUIRE(a.update(q) == vamm::Status::Ok);
  REQUIRE(dynamic.update(q) == vamm::Status::Ok);
  CHECK(a.jacobian() == dynamic.jacobian());
  CHECK(a.tool_pose().matrix() == dynamic.tool_pose().matrix());
}

TEST_CASE("invalid chains are rejected with a reason") {
  std::vector<vamm::ChainJoint<double>> joints(2);
  joints[1].axis.setZero();
  CHECK_THROWS_WITH(vamm::ChainXd(joints), Catch::Contains("joint index = 1: axis"));
  joints[1].axis = Eigen::Vector3d::UnitX();
  joints[0].lower = 1.0;
  joints[0].upper = -1.0;
  CHECK_THROWS_WITH(vamm::ChainXd(joints), Catch::Contains("joint index = 0: lower"));
  joints[0].upper = 2.0;
  joints[0].velocity_limit = 0.0;
  CHECK_THROWS_WITH(vamm::ChainXd(joints), Catch::Contains("velocity limit"));
  joints[0].velocity_limit = 1.0;
  CHECK_NOTHROW(vamm::ChainXd(joints));
  CHECK_THROWS_WITH((vamm::Chain<double, 3>(joints.data(), 2)), Catch::Contains("joints = 2"));
}

TEST_CASE("the chain instantiates for float and agrees with double") {
  auto single = vamm::gen3_chain<float>();
  auto reference = vamm::gen3_chain<double>();
  REQUIRE(single.update(vamm::gen3_q0<float>()) == vamm::Status::Ok);
  REQUIRE(reference.update(vamm::gen3_q0<double>()) == vamm::Status::Ok);
  CHECK((single.jacobian().cast<double>() - reference.jacobian()).norm() < 1e-5);
}

TEST_CASE("a chain with narrowed position limits keeps its kinematics and refuses crossed limits") {
  const auto chain = vamm::gen3_chain<double>();
  Eigen::Matrix<double, 7, 1> lower = chain.lower_limits(), upper = chain.upper_limits();
  lower(3) = 0.6;  // a soft stop for joint 4, inside the Gen3's -2.66
  upper(0) = 1.0;  // and one on a continuous joint
  auto narrowed = chain.with_position_limits(lower, upper);
  CHECK(narrowed.lower_limits() == lower);
  CHECK(narrowed.upper_limits() == upper);
  CHECK(narrowed.velocity_limits() == chain.velocity_limits());
  CHECK(narrowed.effort_limits() == chain.effort_limits());
  auto original = chain;
  const Eigen::Matrix<double, 7, 1> q = Eigen::Matrix<double, 7, 1>::LinSpaced(-0.5, 1.2);
  REQUIRE(original.update(q) == vamm::Status::Ok);
  REQUIRE(narrowed.update(q) == vamm::Status::Ok);
  CHECK(narrowed.jacobian() == original.jacobian());  // the same joints, frames and tool
  CHECK(narrowed.tool_pose().matrix() == original.tool_pose().matrix());

  lower(5) = 3.0;  // above joint 6's upper limit
  CHECK_THROWS_WITH(chain.with_position_limits(lower, upper), Catch::Contains("joint index = 5: lower"));
  CHECK_THROWS_WITH(chain.with_position_limits(Eigen::VectorXd::Zero(6), upper),
                    Catch::Contains("position_limits = 6"));
}
