// Compiled with -fno-exceptions -fno-rtti (see tests/CMakeLists.txt), as firmware builds the core, and run
// on the host and under qemu on aarch64: configuration errors must be reported by validate() and the hot
// path must refuse to run (Status::InvalidConfiguration, zero command) instead of throwing.
#include <catch2/catch.hpp>

#include <string>

#include "vamm/vamm.hpp"

#if defined(__cpp_exceptions)
#error "this test must be built without exceptions"
#endif

namespace {

using Wmm = vamm::MobileManipulator<vamm::MecanumBased, vamm::Chain<double, 7>>;
using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>, 2>;

Wmm mecanum_wmm(double wheel_radius) {
  return Wmm(vamm::MecanumBased(wheel_radius, 0.319, 0.2755), vamm::gen3_chain<double>(),
             vamm::mount_from_xyz_yaw(0.1, 0.0, 0.3, 0.0), 15.0);
}

Eigen::Matrix<double, 10, 1> q0() {
  Eigen::Matrix<double, 10, 1> q;
  q << 0.0, 0.0, 0.0, vamm::gen3_q0<double>();
  return q;
}

}  // namespace

TEST_CASE("without exceptions a bad gain is refused by status and the admittance commands nothing") {
  vamm::VariableParameters<double> bad = vamm::paper_variable_parameters<double>();
  bad.translational.xi = -80.0;
  vamm::VariableAdmittance<double> admittance(bad);
  const vamm::Validation v = admittance.validate();
  REQUIRE_FALSE(v.valid());
  CHECK(std::string(v.field) == "translational.xi");
  CHECK(v.value == -80.0);

  vamm::Wrench<double> push = vamm::Wrench<double>::Zero();
  push(0) = 10.0;
  CHECK(admittance.step(vamm::Pose<double>::identity(), vamm::Twist<double>::Zero(), push, 1e-3) ==
        vamm::Status::InvalidConfiguration);
  CHECK(admittance.compliant_twist().isZero());
}

TEST_CASE("without exceptions a bad base model is refused and the whole controller commands zero") {
  typename Controller::Config config;
  config.admittance = vamm::paper_variable_parameters<double>();
  Controller controller(mecanum_wmm(-0.0759), config);
  CHECK_FALSE(controller.validate().valid());

  const vamm::Pose<double> reference = vamm::Pose<double>::identity();
  const Eigen::Vector2d base_reference = Eigen::Vector2d::Zero();
  CHECK(controller.step(q0(), vamm::Wrench<double>::Zero(), reference, vamm::Twist<double>::Zero(),
                        base_reference, base_reference, 1e-3) == vamm::Status::InvalidConfiguration);
  CHECK(controller.command().isZero());
}

TEST_CASE("without exceptions a bad tracking gain is refused, and a good configuration runs") {
  typename Controller::Config config;
  config.admittance = vamm::paper_variable_parameters<double>();
  config.ee_tracking_gain(3) = 0.0;
  const Controller bad(mecanum_wmm(0.0759), config);
  CHECK(std::string(bad.validate().field) == "ee_tracking_gain");

  config.ee_tracking_gain(3) = 40.0;
  Controller good(mecanum_wmm(0.0759), config);
  REQUIRE(good.validate().valid());
  Wmm model = mecanum_wmm(0.0759);
  REQUIRE(model.update(q0()) == vamm::Status::Ok);
  const vamm::Pose<double> here{model.ee_pose().translation(), Eigen::Quaterniond(model.ee_pose().linear())};
  good.reset(here);
  const Eigen::Vector2d base_reference = Eigen::Vector2d::Zero();
  CHECK(good.step(q0(), vamm::Wrench<double>::Zero(), here, vamm::Twist<double>::Zero(), base_reference,
                  base_reference, 1e-3) == vamm::Status::Ok);
  // At rest on its reference with no wrench, the controller commands (numerically) nothing.
  CHECK(good.command().norm() < 1e-9);
}

TEST_CASE("without exceptions a chain given limits of the wrong size is invalid and refuses to update") {
  const auto gen3 = vamm::gen3_chain<double>();
  const vamm::ChainXd chain(&gen3.joint(0), gen3.joints(), gen3.tool_offset());
  const Eigen::VectorXd six = Eigen::VectorXd::Zero(6);
  const Eigen::VectorXd upper = chain.upper_limits();
  vamm::ChainXd narrowed = chain.with_position_limits(six, upper);
  REQUIRE_FALSE(narrowed.valid());
  CHECK(std::string(narrowed.validate().field) == "joint index");  // its limits are NaN
  CHECK(narrowed.update(Eigen::VectorXd::Zero(7)) == vamm::Status::InvalidConfiguration);
  // The right size gives a valid chain with the new limits.
  Eigen::VectorXd lower = chain.lower_limits();
  lower(3) = 0.6;
  const vamm::ChainXd soft = chain.with_position_limits(lower, upper);
  REQUIRE(soft.valid());
  CHECK(soft.lower_limits()(3) == 0.6);
}
