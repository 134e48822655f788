#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "vamm/base.hpp"
#include "vamm/controller.hpp"
#include "vamm/gains.hpp"
#include "vamm/gen3.hpp"
#include "vamm/joint_range.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace {

using Gen3 = vamm::Chain<double, 7>;
using MecanumWmm = vamm::MobileManipulator<vamm::MecanumBased, Gen3>;
using FixedController = vamm::Controller<MecanumWmm, vamm::FixedGains<double>, 2>;
using Vector7 = Eigen::Matrix<double, 7, 1>;
using Vector10 = Eigen::Matrix<double, 10, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();

MecanumWmm mecanum_wmm() {
  return MecanumWmm(vamm::MecanumBased(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
                    vamm::mount_from_xyz_yaw(0.1, 0.0, 0.3, 0.0), 15.0);
}

Vector10 q0() {
  Vector10 q;
  q << 0.2, -0.1, 0.3, vamm::gen3_q0<double>();
  return q;
}

vamm::Pose<double> ee_pose_at(MecanumWmm model, const Vector10& q) {
  REQUIRE(model.update(q) == vamm::Status::Ok);
  return {model.ee_pose().translation(), Eigen::Quaterniond(model.ee_pose().linear())};
}

}  // namespace

TEST_CASE("the joint-range velocity is gain times the distance back into the range, zero inside") {
  vamm::JointRangeKeeping<double, 7> range;
  range.lower << -1.0, -kInf, 0.3, -kInf, -2.0, -kInf, -kInf;
  range.upper << 1.0, kInf, kInf, kInf, 2.0, 0.5, kInf;
  range.gain = 4.0;
  REQUIRE(range.validate());
  Vector7 q;
  q << -1.5, 100.0, 0.1, -100.0, 0.0, 0.9, 0.0;
  Vector7 v = Vector7::Constant(1.0);  // add_velocity adds to what is there
  range.add_velocity(q, v);
  Vector7 expected;
  expected << 1.0 + 4.0 * 0.5, 1.0, 1.0 + 4.0 * 0.2, 1.0, 1.0, 1.0 - 4.0 * 0.4, 1.0;
  CHECK((v - expected).norm() < 1e-12);
  // A free range (the default) adds exactly nothing, even far out.
  vamm::JointRangeKeeping<double, 7> free_range;
  free_range.gain = 4.0;
  Vector7 w = Vector7::Zero();
  free_range.add_velocity(Vector7::Constant(1e6), w);
  CHECK(w.isZero(0.0));
}

TEST_CASE("a bad joint range is refused, naming the field") {
  vamm::JointRangeKeeping<double, 7> range;
  range.gain = -1.0;
  CHECK(std::string(range.validate().field) == "joint_range.gain");
  range.gain = 1.0;
  range.lower(2) = 0.5;
  range.upper(2) = 0.4;
  const vamm::Validation crossed = range.validate();
  CHECK(std::string(crossed.field) == "joint_range.lower");
  CHECK(crossed.value == 0.5);
  range.upper(2) = std::nan("");
  CHECK(std::string(range.validate().field) == "joint_range.upper");
  range.upper(2) = kInf;
  range.lower(2) = kInf;
  CHECK(std::string(range.validate().field) == "joint_range.lower");

  // A dynamic range must have one entry per arm joint once it is on.
  vamm::JointRangeKeeping<double> dynamic;
  CHECK(dynamic.validate_for(7));  // off and empty: fine
  dynamic.gain = 1.0;
  const vamm::Validation empty = dynamic.validate_for(7);
  CHECK(std::string(empty.field) == "joint_range.lower");
  CHECK(empty.value == 0.0);
  dynamic.lower = Eigen::VectorXd::Constant(7, -kInf);
  dynamic.upper = Eigen::VectorXd::Constant(6, kInf);
  CHECK(std::string(dynamic.validate_for(7).field) == "joint_range.upper");
  dynamic.upper = Eigen::VectorXd::Constant(7, kInf);
  CHECK(dynamic.validate_for(7));

  FixedController::Config config;
  config.joint_range.gain = 2.0;
  config.joint_range.lower(3) = 1.0;
  config.joint_range.upper(3) = 0.9;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: joint_range.lower = 1: must not exceed joint_range.upper");
}

TEST_CASE("inside its range the joint-range level leaves eq. 6's command exactly as it is") {
  const Vector10 q = q0();
  const vamm::Pose<double> x_e = ee_pose_at(mecanum_wmm(), q);
  vamm::Pose<double> reference = x_e;
  reference.position.x() += 0.003;
  const Eigen::Vector2d base = q.head<2>() + Eigen::Vector2d(0.01, -0.02), rate(0.02, 0.0);
  FixedController plain(mecanum_wmm(), FixedController::Config{});
  FixedController::Config config;
  config.joint_range.lower = q.tail<7>().array() - 0.1;
  config.joint_range.upper = q.tail<7>().array() + 0.1;
  config.joint_range.gain = 5.0;
  FixedController kept(mecanum_wmm(), config);
  plain.reset(x_e);
  kept.reset(x_e);
  REQUIRE(plain.step(q, vamm::Wrenchd::Zero(), reference, vamm::Twistd::Zero(), base, rate, 1e-3) ==
          vamm::Status::Ok);
  REQUIRE(kept.step(q, vamm::Wrenchd::Zero(), reference, vamm::Twistd::Zero(), base, rate, 1e-3) ==
          vamm::Status::Ok);
  CHECK(plain.command().norm() > 1e-3);
  CHECK((kept.command() - plain.command()).norm() == 0.0);
}

TEST_CASE("a joint outside its preferred range returns to it within the null space of both tasks") {
  // At q0 joint 3 sits at 0 with its axis in line with joint 1's (q2 = 0): turning one against the other
  // is self-motion that neither task sees. A preferred range from 0.4 rad up pulls it there while the EE
  // and base references hold still.
  Vector10 q = q0();
  constexpr int kJoint3 = 5;  // its coordinate in q = [x, y, theta, q_m]
  constexpr double kLower = 0.4;
  const double start = q(kJoint3);
  REQUIRE(start < kLower);
  MecanumWmm model = mecanum_wmm();
  const vamm::Pose<double> x_e = ee_pose_at(model, q);
  const Eigen::Vector2d x_b = q.head<2>();
  FixedController::Config config;
  config.joint_range.lower(2) = kLower;
  config.joint_range.gain = 2.0;
  FixedController controller(model, config);
  controller.reset(x_e);
  const double dt = 1e-3;
  REQUIRE(controller.step(q, vamm::Wrenchd::Zero(), x_e, vamm::Twistd::Zero(), x_b, Eigen::Vector2d::Zero(),
                          dt) == vamm::Status::Ok);
  // At rest on the references v = N v_0: J v = 0 and J_b v = 0, and joint 3 moves up.
  const Eigen::VectorXd v = controller.command();
  REQUIRE(model.update(q) == vamm::Status::Ok);
  CHECK(v(4 + 2) > 0.0);  // v = [4 wheel speeds; arm joint speeds]
  CHECK((model.ee_jacobian() * v).norm() < 1e-9);
  CHECK((model.base_task_jacobian(vamm::leading_base_rows<2>()) * v).norm() < 1e-9);
  CHECK(controller.report().resolution.secondary.scale == 1.0);

  double previous = start;
  for (int k = 0; k < 4000; ++k) {
    REQUIRE(controller.step(q, vamm::Wrenchd::Zero(), x_e, vamm::Twistd::Zero(), x_b,
                            Eigen::Vector2d::Zero(), dt) == vamm::Status::Ok);
    REQUIRE(model.update(q) == vamm::Status::Ok);
    q += dt * model.coordinate_rates(controller.command());
    // N is positive semi-definite, so joint 3's share of N v_0 never points away from the range, and
    // v_0 vanishes at its edge: the approach is monotone and never overshoots.
    REQUIRE(q(kJoint3) >= previous - 1e-12);
    REQUIRE(q(kJoint3) <= kLower + 1e-9);
    previous = q(kJoint3);
  }
  INFO("q3 " << start << " -> " << q(kJoint3));
  // 4 s at the time constant 1 / gain = 0.5 s, slowed by N's share of joint 3 (1/2 for two in-line axes).
  CHECK(q(kJoint3) > kLower - 0.25 * (kLower - start));
  const vamm::Pose<double> x_end = ee_pose_at(model, q);
  CHECK((x_end.position - x_e.position).norm() < 1e-6);
  CHECK(x_end.orientation.angularDistance(x_e.orientation) < 1e-6);
  CHECK((q.head<2>() - x_b).norm() < 1e-6);
}
