#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>

#include "vamm/gen3.hpp"
#include "vamm/urdf.hpp"

namespace {

const std::string kGen3 = std::string(VAMM_SOURCE_DIR) + "/sim/models/gen3/gen3.urdf";

// A base, a prismatic lift, a fixed bracket, a continuous wrist and a fixed tool, written by hand.
const char* kLift = R"(<?xml version="1.0"?>
<robot name="lift">
  <link name="base"/>
  <link name="carriage"/>
  <link name="bracket"/>
  <link name="wrist"/>
  <link name="tool"/>
  <link name="side"/>
  <joint name="lift" type="prismatic">
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
    <parent link="base"/><child link="carriage"/>
    <axis xyz="0 0 2"/>
    <limit lower="-0.1" upper="0.4" effort="100" velocity="0.3"/>
  </joint>
  <joint name="bracket_mount" type="fixed">
    <origin xyz="0.2 0 0" rpy="0 0 1.5707963267948966"/>
    <parent link="carriage"/><child link="bracket"/>
  </joint>
  <joint name="wrist" type="continuous">
    <origin xyz="0.1 0 0" rpy="0 0 0"/>
    <parent link="bracket"/><child link="wrist"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <parent link="wrist"/><child link="tool"/>
  </joint>
  <joint name="side_mount" type="fixed">
    <parent link="base"/><child link="side"/>
  </joint>
</robot>)";

std::string with_joint_type(const std::string& type) {
  std::string text = kLift;
  const std::string from = "name=\"wrist\" type=\"continuous\"";
  text.replace(text.find(from), from.size(), "name=\"wrist\" type=\"" + type + "\"");
  return text;
}

}  // namespace

TEST_CASE("the Gen3 URDF gives the same chain as the built-in Gen3 model") {
  const auto loaded = vamm::urdf::load_chain_from_file(kGen3, "base_link", "tool_frame");
  const auto reference = vamm::gen3_chain<double>();
  REQUIRE(loaded.chain.joints() == 7);
  CHECK(loaded.joint_names.front() == "joint_1");
  CHECK(loaded.link_names.back() == "bracelet_link");
  for (int i = 0; i < 7; ++i) {
    CHECK((loaded.chain.joint(i).origin.matrix() - reference.joint(i).origin.matrix()).norm() < 1e-12);
    CHECK((loaded.chain.joint(i).axis - reference.joint(i).axis).norm() < 1e-15);
  }
  CHECK((loaded.chain.tool_offset().matrix() - reference.tool_offset().matrix()).norm() < 1e-12);
  CHECK(loaded.chain.velocity_limits() == reference.velocity_limits());
  CHECK(loaded.chain.effort_limits() == reference.effort_limits());
  CHECK(loaded.chain.lower_limits() == reference.lower_limits());
  CHECK(loaded.chain.upper_limits() == reference.upper_limits());

  std::mt19937 rng(1);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  auto a = loaded.chain;
  auto b = reference;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::Matrix<double, 7, 1> q;
    for (int i = 0; i < 7; ++i) q(i) = angle(rng);
    REQUIRE(a.update(q) == vamm::Status::Ok);
    REQUIRE(b.update(q) == vamm::Status::Ok);
    CHECK((a.tool_pose().matrix() - b.tool_pose().matrix()).norm() < 1e-12);
    CHECK((a.jacobian() - b.jacobian()).norm() < 1e-12);
  }
}

TEST_CASE("a fixed-size chain loads when the joint count matches, and is refused otherwise") {
  auto chain = vamm::urdf::chain_from_file<double, 7>(kGen3, "base_link", "end_effector_link");
  REQUIRE(chain.update(vamm::gen3_q0<double>()) == vamm::Status::Ok);
  // Without the 0.12 m tool the flange sits 0.12 m back along the tool axis (+x at q0).
  auto with_tool = vamm::gen3_chain<double>();
  REQUIRE(with_tool.update(vamm::gen3_q0<double>()) == vamm::Status::Ok);
  CHECK((with_tool.tool_pose().translation() - chain.tool_pose().translation() - Eigen::Vector3d(0.12, 0, 0))
            .norm() < 1e-9);
  CHECK_THROWS_WITH((vamm::urdf::chain_from_file<double, 6>(kGen3, "base_link", "tool_frame")),
                    Catch::Contains("7 moving joints, expected 6"));
}

TEST_CASE("prismatic, continuous and fixed joints of a hand-written URDF") {
  const auto loaded = vamm::urdf::load_chain_from_string(kLift, "base", "tool");
  auto chain = loaded.chain;
  REQUIRE(chain.joints() == 2);
  CHECK(chain.joint(0).type == vamm::JointType::Prismatic);
  CHECK(chain.joint(1).type == vamm::JointType::Revolute);
  CHECK(chain.lower_limits()(0) == -0.1);
  CHECK(chain.velocity_limits()(0) == 0.3);
  CHECK(std::isinf(chain.upper_limits()(1)));
  CHECK(std::isinf(chain.velocity_limits()(1)));  // no <limit> on the continuous joint

  const double lift = 0.25, wrist = 0.4;
  REQUIRE(chain.update(Eigen::Vector2d(lift, wrist)) == vamm::Status::Ok);
  // By hand: carriage at z = 0.5 + lift; the bracket turns by pi/2, so its x is the world y; the wrist
  // sits 0.1 along it and the tool 0.3 along the wrist's x, turned by a further `wrist`.
  const double heading = double(EIGEN_PI) / 2 + wrist;
  const Eigen::Vector3d expected(0.2 + 0.3 * std::cos(heading), 0.1 + 0.3 * std::sin(heading), 0.5 + lift);
  CHECK((chain.tool_pose().translation() - expected).norm() < 1e-12);
  CHECK(chain.jacobian().col(0).isApprox((Eigen::Matrix<double, 6, 1>() << 0, 0, 1, 0, 0, 0).finished()));
}

TEST_CASE("URDF errors name the source and the reason") {
  using vamm::urdf::chain_from_file;
  using vamm::urdf::chain_from_string;
  CHECK_THROWS_WITH(chain_from_file("no/such/robot.urdf", "a", "b"),
                    Catch::Contains("no/such/robot.urdf") && Catch::Contains("missing file"));
  CHECK_THROWS_WITH(chain_from_string("<robot name='x'><link></robot", "a", "b"),
                    Catch::Contains("<string>") && Catch::Contains("parse failure"));
  CHECK_THROWS_WITH(chain_from_file(kGen3, "base_link", "gripper"),
                    Catch::Contains("gen3.urdf") && Catch::Contains("unknown link 'gripper'"));
  CHECK_THROWS_WITH(chain_from_file(kGen3, "tool_frame", "base_link"), Catch::Contains("no path"));
  CHECK_THROWS_WITH(chain_from_string(kLift, "side", "tool"), Catch::Contains("no path"));
  CHECK_THROWS_WITH(chain_from_string(with_joint_type("floating"), "base", "tool"),
                    Catch::Contains("joint 'wrist' has unsupported type floating"));
  CHECK_THROWS_WITH(chain_from_string(with_joint_type("planar"), "base", "tool"),
                    Catch::Contains("unsupported type planar"));
  CHECK_THROWS_WITH(chain_from_string(kLift, "wrist", "tool"), Catch::Contains("no moving joint"));
  CHECK_THROWS_AS(chain_from_string(kLift, "base", "nowhere"), std::invalid_argument);
}
