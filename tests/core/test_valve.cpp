#include <catch2/catch.hpp>

#include <cmath>

#include "vamm/valve.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using Valve = vamm::Valve<double>;
using Parameters = vamm::ValveParameters<double>;

const double kPi = std::acos(-1.0);

Parameters tilted_valve() {
  Parameters p;
  p.hub_position = Vec3(0.8, -0.3, 0.9);
  p.yaw = 2.5;
  p.rim_radius = 0.16;
  p.grasp_angle = 0.7;
  return p;
}

}  // namespace

TEST_CASE("valve: the default grasp is the top of the wheel, held with the gripper's x toward the hub",
          "[valve]") {
  const Valve valve;
  const Vec3 hub(0.85, 0.0, 1.05);
  CHECK(valve.stem_axis().isApprox(Vec3(-1, 0, 0), 1e-12));
  CHECK(valve.grasp_position(0.0).isApprox(hub + Vec3(0, 0, 0.125), 1e-12));
  const Eigen::Matrix3d gripper = valve.grasp_orientation(0.0).toRotationMatrix();
  CHECK(gripper.col(0).isApprox(Vec3(0, 0, -1), 1e-12));  // toward the hub
  CHECK(gripper.col(2).isApprox(Vec3(1, 0, 0), 1e-12));   // into the valve
  // Opening turns the top of the wheel to the robot's left (+y) as it looks along +x: counter-clockwise.
  CHECK(valve.grasp_position(kPi / 2).isApprox(hub + Vec3(0, 0.125, 0), 1e-12));
  CHECK(valve.grasp_position(-kPi / 2).isApprox(hub + Vec3(0, -0.125, 0), 1e-12));
}

TEST_CASE("valve: the grasp point stays on the rim circle and the gripper turns with the wheel", "[valve]") {
  const Valve valve(tilted_valve());
  const Vec3 s = valve.stem_axis();
  CHECK(s.norm() == Approx(1.0));
  CHECK(s.z() == Approx(0.0).margin(1e-15));
  for (double angle = -3.0; angle <= 3.0; angle += 0.25) {
    const Vec3 from_hub = valve.grasp_position(angle) - valve.hub_position();
    CHECK(from_hub.norm() == Approx(0.16));
    CHECK(from_hub.dot(s) == Approx(0.0).margin(1e-14));
    const Eigen::Matrix3d gripper = valve.grasp_orientation(angle).toRotationMatrix();
    CHECK(gripper.determinant() == Approx(1.0));
    CHECK((gripper.transpose() * gripper).isIdentity(1e-12));
    CHECK(gripper.col(0).isApprox(-from_hub / 0.16, 1e-12));
    CHECK(gripper.col(2).isApprox(-s, 1e-12));
  }
  // grasp_angle places the point about s from the top: the top at grasp_angle 0, turned by 0.7.
  Parameters top = tilted_valve();
  top.grasp_angle = 0.0;
  CHECK(valve.grasp_position(0.0).isApprox(Valve(top).grasp_position(0.7), 1e-12));
  CHECK(Valve(top).grasp_position(0.0).isApprox(top.hub_position + Vec3(0, 0, 0.16), 1e-12));
}

TEST_CASE("valve: the grasp twist is the derivative of the grasp pose", "[valve]") {
  const Valve valve(tilted_valve());
  const double h = 1e-6;
  for (double angle : {-2.0, -0.3, 0.0, 0.9, 2.8}) {
    const double rate = 0.7;
    const vamm::Twist<double> twist = valve.grasp_twist(angle, rate);
    const Vec3 velocity =
        (valve.grasp_position(angle + rate * h) - valve.grasp_position(angle - rate * h)) / (2 * h);
    const Vec3 omega = vamm::quat_log(vamm::error_quaternion(valve.grasp_orientation(angle + rate * h),
                                                             valve.grasp_orientation(angle - rate * h))) /
                       (2 * h);
    CHECK((twist.head<3>() - velocity).norm() < 1e-8);
    CHECK((twist.tail<3>() - omega).norm() < 1e-8);
  }
}

TEST_CASE("valve: the angle read back from a held gripper frame", "[valve]") {
  const Valve valve(tilted_valve());
  for (double angle = -3.1; angle <= 3.1; angle += 0.2) {
    const Eigen::Quaterniond held = valve.grasp_orientation(angle);
    CHECK(valve.valve_angle_held(held) == Approx(angle).margin(1e-12));
    // q and -q are the same frame.
    CHECK(valve.valve_angle_held(Eigen::Quaterniond(-held.coeffs())) == Approx(angle).margin(1e-12));
  }
  CHECK(std::abs(valve.valve_angle_held(valve.grasp_orientation(kPi + 0.1))) == Approx(kPi - 0.1));
}

TEST_CASE("valve: bad parameters are refused, naming the field", "[valve]") {
  Parameters p;
  p.rim_radius = 0.0;
  CHECK_THROWS_WITH(Valve(p), Catch::Contains("rim_radius"));
  p = Parameters();
  p.hub_position.y() = std::nan("");
  CHECK_THROWS_WITH(Valve(p), Catch::Contains("hub_position"));
  p = Parameters();
  p.yaw = INFINITY;
  CHECK_THROWS_WITH(Valve(p), Catch::Contains("yaw"));
  p = Parameters();
  p.grasp_angle = std::nan("");
  CHECK_FALSE(p.validate().valid());
  CHECK(std::string(p.validate().field) == "grasp_angle");
}
