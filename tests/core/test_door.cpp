#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <string>

#include "vamm/door.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Door = vamm::Door<double>;
using Parameters = vamm::DoorParameters<double>;

const double kPi = std::acos(-1.0);

// Distance from a point to the line through `on` along unit `axis`.
double distance_to_line(const Vec3& point, const Vec3& on, const Vec3& axis) {
  const Vec3 d = point - on;
  return (d - d.dot(axis) * axis).norm();
}

// Angle of the rotation between two unit quaternions (atan2 keeps precision near zero).
double angle_between(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return vamm::quat_log(vamm::error_quaternion(a, b)).norm();
}

Mat3 rz(double angle) {
  Mat3 r;
  r << std::cos(angle), -std::sin(angle), 0, std::sin(angle), std::cos(angle), 0, 0, 0, 1;
  return r;
}

}  // namespace

TEST_CASE("default door: grasp frame where the simulation's door model puts its grasp site", "[door]") {
  // By hand from door.xml: door frame at (2.2, 0.7, 0) with yaw -90 deg; lever body at (0.8, -0.04, 1.0),
  // grasp site at (-0.1, -0.06, 0) in the lever body, xyaxes (0 0 -1) (-1 0 0).
  const Door door;
  const Mat3 frame = rz(-kPi / 2);
  const Vec3 hinge(2.2, 0.7, 0.0);
  const Vec3 expected = hinge + frame * (Vec3(0.8, -0.04, 1.0) + Vec3(-0.1, -0.06, 0.0));
  CHECK((door.grasp_position(0.0, 0.0) - expected).norm() < 1e-12);
  CHECK((expected - Vec3(2.10, 0.0, 1.0)).norm() < 1e-12);

  Mat3 site;
  site.col(0) = frame * Vec3(0, 0, -1);
  site.col(1) = frame * Vec3(-1, 0, 0);
  site.col(2) = site.col(0).cross(site.col(1));
  const Mat3 r = door.grasp_orientation(0.0, 0.0).toRotationMatrix();
  CHECK((r - site).norm() < 1e-12);
  // The Gen3's tool orientation at q0 (DESIGN.md, Euler XYZ [-pi/2, pi/2, -pi/2]).
  Mat3 tool_q0;
  tool_q0 << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  CHECK((r - tool_q0).norm() < 1e-12);

  CHECK((door.push_direction() - Vec3::UnitX()).norm() < 1e-12);
  CHECK((door.hinge_axis() - Vec3::UnitZ()).norm() < 1e-12);
  // The lever joint of door.xml turns about its local -y, which is world -x.
  CHECK((door.lever_axis() - (-Vec3::UnitX())).norm() < 1e-12);
  CHECK(distance_to_line(Vec3(2.18, -0.1, 1.0), door.lever_axis_point(), door.lever_axis()) < 1e-12);
}

TEST_CASE("lever arc: constant radius about the lever axis, down by r sin(throw) at the throw", "[door]") {
  const Door door;
  const Vec3 axis_point = door.lever_axis_point();
  const Vec3 axis = door.lever_axis();
  const Vec3 closed = door.grasp_position(0.0, 0.0);
  for (int i = 0; i <= 45; ++i) {
    const double phi = door.lever_throw() * i / 45.0;
    const Vec3 p = door.grasp_position(phi, 0.0);
    CHECK(distance_to_line(p, axis_point, axis) == Approx(0.1).margin(1e-12));
    CHECK((p - closed).dot(axis) == Approx(0.0).margin(1e-12));  // stays in the lever's plane
    CHECK(p.z() <= closed.z() + 1e-12);                          // pressing goes down
  }
  const Vec3 pressed = door.grasp_position(door.lever_throw(), 0.0);
  CHECK(pressed.z() == Approx(1.0 - 0.1 * std::sin(kPi / 4)).margin(1e-12));
  // The arm points toward the hinge (+y in the world for this door); pressing shortens that reach.
  CHECK(pressed.y() == Approx(-0.1 + 0.1 * std::cos(kPi / 4)).margin(1e-12));
  // The grasp frame turns with the lever by the lever angle about the lever axis.
  const Eigen::Quaterniond turned = door.grasp_orientation(0.3, 0.0);
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, -Vec3::UnitX())) * door.grasp_orientation(0.0, 0.0);
  CHECK(angle_between(turned, expected) < 1e-9);
}

TEST_CASE("swing arc: the grasp point goes where the rotated door puts it", "[door]") {
  const Door door;
  const Vec3 hinge = door.hinge_position();
  const double phi = door.lever_throw();
  const Vec3 held = door.grasp_position(phi, 0.0);
  for (int i = 0; i <= 20; ++i) {
    const double theta = 1.2 * i / 20.0;
    const Vec3 p = door.grasp_position(phi, theta);
    // Independent: the rotation of the whole panel by theta about the vertical through the hinge.
    const Vec3 expected = hinge + rz(theta) * (held - hinge);
    CHECK((p - expected).norm() < 1e-12);
    CHECK(distance_to_line(p, hinge, Vec3::UnitZ()) == Approx((held - hinge).head<2>().norm()).margin(1e-12));
    CHECK(p.z() == Approx(held.z()).margin(1e-12));
    // The gripper keeps pointing into the (rotated) panel.
    const Mat3 r = door.grasp_orientation(phi, theta).toRotationMatrix();
    CHECK((r.col(2) - door.push_direction(theta)).norm() < 1e-12);
  }
  // Opening moves the free side away from the robot (+x), the latch side toward the hinge (+y).
  const Vec3 open = door.grasp_position(phi, 0.5);
  CHECK(open.x() > held.x() + 0.2);
  CHECK(open.y() > held.y());
}

TEST_CASE("grasp twist equals finite differences of the grasp frame", "[door]") {
  const Door door;
  const double h = 1e-6;
  for (const auto& state :
       {std::array<double, 4>{0.2, 0.0, 0.7, 0.0}, std::array<double, 4>{0.785, 0.4, 0.0, 0.3},
        std::array<double, 4>{0.5, 0.9, -0.4, 0.6}}) {
    const double phi = state[0], theta = state[1], phi_rate = state[2], theta_rate = state[3];
    const auto at = [&](double t) { return door.grasp_pose(phi + t * phi_rate, theta + t * theta_rate); };
    const vamm::Pose<double> ahead = at(h), behind = at(-h);
    const Vec3 v = (ahead.position - behind.position) / (2 * h);
    const Vec3 omega =
        vamm::quat_log(vamm::error_quaternion(ahead.orientation, behind.orientation)) / (2 * h);
    const vamm::Twist<double> twist = door.grasp_twist(phi, theta, phi_rate, theta_rate);
    CHECK((twist.head<3>() - v).norm() < 1e-7);
    CHECK((twist.tail<3>() - omega).norm() < 1e-7);
  }
}

TEST_CASE("a door hinged on the right mirrors the left one", "[door]") {
  Parameters p;
  p.hinge_position = Vec3(2.2, -0.7, 0.0);
  p.yaw = kPi / 2;  // the panel runs from the hinge toward +y
  p.hinge_side = vamm::HingeSide::Right;
  const Door right(p);
  const Door left;
  CHECK((right.push_direction() - Vec3::UnitX()).norm() < 1e-12);
  CHECK((right.hinge_axis() + Vec3::UnitZ()).norm() < 1e-12);
  for (const double phi : {0.0, 0.4, 0.785}) {
    for (const double theta : {0.0, 0.3, 0.9}) {
      const Vec3 l = left.grasp_position(phi, theta);
      const Vec3 r = right.grasp_position(phi, theta);
      CHECK((r - Vec3(l.x(), -l.y(), l.z())).norm() < 1e-12);
      // The gripper's approach axis is mirrored too, and it still points into the panel.
      CHECK((right.grasp_orientation(phi, theta).toRotationMatrix().col(2) - right.push_direction(theta))
                .norm() < 1e-12);
    }
  }
}

// A right-hinged door turned to face the robot from another side, as a second geometry.
Parameters right_hinged() {
  Parameters p;
  p.hinge_position = Vec3(2.2, -0.7, 0.0);
  p.yaw = kPi / 2;
  p.hinge_side = vamm::HingeSide::Right;
  return p;
}

TEST_CASE("the lever axis point held: the grasp pose less the lever's arm, at any lever and door angle",
          "[door]") {
  for (const Parameters& p : {Parameters(), right_hinged()}) {
    const Door door(p);
    for (const double phi : {0.0, 0.3, 0.785}) {
      for (const double theta : {0.0, 0.4, 1.1}) {
        const Vec3 held = door.lever_axis_point_held(door.grasp_pose(phi, theta));
        CHECK((held - door.lever_axis_point(theta)).norm() < 1e-12);
        // Independent of the lever: the point on the lever axis line, grasp_radius from the grasp point.
        CHECK(distance_to_line(held, door.lever_axis_point(theta), door.lever_axis(theta)) < 1e-12);
        CHECK((held - door.grasp_position(phi, theta)).norm() == Approx(p.grasp_radius).epsilon(1e-12));
      }
    }
  }
}

TEST_CASE("a door re-anchored on its true hinge and lever point is the true door", "[door]") {
  for (const Parameters& truth : {Parameters(), right_hinged()}) {
    // The estimate: the hinge 3 cm off along the panel and 1 cm across, the lever 3 cm further out and
    // 2 cm low, the panel 2 deg off.
    Parameters estimate = truth;
    estimate.hinge_position += Vec3(0.03, 0.01, 0.0);
    estimate.lever_axis_distance += 0.03;
    estimate.lever_height -= 0.02;
    estimate.yaw += 2.0 * kPi / 180.0;
    const Door true_door(truth);
    const Parameters refit = vamm::door_about_hinge(estimate, Eigen::Vector2d(truth.hinge_position.head<2>()),
                                                    true_door.lever_axis_point(0.0));
    REQUIRE(refit.validate().valid());
    CHECK(refit.yaw == Approx(truth.yaw).margin(1e-12));
    CHECK(refit.lever_axis_distance == Approx(truth.lever_axis_distance).epsilon(1e-12));
    CHECK(refit.lever_height == Approx(truth.lever_height).epsilon(1e-12));
    // The latch edge keeps its distance from the lever (the estimate's 0.1 m).
    CHECK(refit.panel_width - refit.lever_axis_distance ==
          Approx(estimate.panel_width - estimate.lever_axis_distance).epsilon(1e-12));
    const Door door(refit);
    for (const double phi : {0.0, 0.785})
      for (const double theta : {0.0, 0.7}) {
        CHECK((door.grasp_position(phi, theta) - true_door.grasp_position(phi, theta)).norm() < 1e-12);
        CHECK(angle_between(door.grasp_orientation(phi, theta), true_door.grasp_orientation(phi, theta)) <
              1e-12);
      }
  }
  // A lever point within the standoff of the hinge fits no panel: the result fails validation.
  const Parameters estimate;
  const Parameters none = vamm::door_about_hinge(
      estimate, Eigen::Vector2d(estimate.hinge_position.head<2>()),
      Vec3(estimate.hinge_position + Vec3(0.05, 0.0, 1.0)));
  CHECK(std::string(none.validate().field) == "lever_axis_distance");
}

TEST_CASE("door parameters are validated with the offending field named", "[door]") {
  CHECK(Parameters().validate().valid());
  Parameters p;
  p.latch_release = 1.0;  // beyond the 45 deg throw
  CHECK(std::string(p.validate().field) == "latch_release");
  CHECK_THROWS_WITH(Door(p), Catch::Contains("latch_release"));
  p = Parameters();
  p.grasp_radius = 0.9;  // the lever arm would reach past the hinge
  CHECK(std::string(p.validate().field) == "lever_axis_distance");
  p = Parameters();
  p.yaw = std::nan("");
  CHECK(std::string(p.validate().field) == "yaw");
  p = Parameters();
  p.lever_throw = 2.0;
  CHECK(std::string(p.validate().field) == "lever_throw");
}

TEST_CASE("float and double doors agree", "[door]") {
  const vamm::Door<float> f;
  const Door d;
  const Eigen::Vector3f pf = f.grasp_position(0.6f, 0.5f);
  CHECK((pf.cast<double>() - d.grasp_position(0.6, 0.5)).norm() < 1e-5);
}
