#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "pose_finite_difference.hpp"
#include "vamm/door_trajectory.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using Pose = vamm::Pose<double>;
using Twist = vamm::Twist<double>;
using Trajectory = vamm::DoorTrajectory<double>;

const double kPi = std::acos(-1.0);

double distance_to_line(const Vec3& point, const Vec3& on, const Vec3& axis) {
  const Vec3 d = point - on;
  return (d - d.dot(axis) * axis).norm();
}

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return vamm::quat_log(vamm::error_quaternion(a, b)).norm();
}

using vamm::testing::finite_difference;

}  // namespace

TEST_CASE("minimum-jerk progress: rest at both ends, derivatives by finite differences, peak bounds",
          "[door_trajectory]") {
  const double duration = 2.5;
  const auto at = [&](double t) { return vamm::detail::minimum_jerk(t, duration); };
  CHECK(at(0.0).progress == 0.0);
  CHECK(at(duration).progress == 1.0);
  CHECK(at(-1.0).rate == 0.0);
  CHECK(at(duration + 1.0).rate == 0.0);
  CHECK(at(duration / 2).progress == Approx(0.5));
  double peak_rate = 0.0, peak_acceleration = 0.0;
  const double h = 1e-6;
  for (int i = 1; i < 250; ++i) {
    const double t = duration * i / 250.0;
    CHECK(at(t).rate == Approx((at(t + h).progress - at(t - h).progress) / (2 * h)).margin(1e-7));
    CHECK(at(t).acceleration == Approx((at(t + h).rate - at(t - h).rate) / (2 * h)).margin(1e-6));
    peak_rate = std::max(peak_rate, at(t).rate);
    peak_acceleration = std::max(peak_acceleration, std::abs(at(t).acceleration));
  }
  CHECK(peak_rate == Approx(1.875 / duration).epsilon(1e-3));
  CHECK(peak_acceleration == Approx(10.0 / std::sqrt(3.0) / (duration * duration)).epsilon(1e-3));
  // The shortest duration meets the tighter of the two bounds exactly.
  const double t_min = vamm::detail::minimum_jerk_duration(1.0, 0.25, 0.25);
  CHECK(t_min == Approx(1.875 / 0.25));
  CHECK(vamm::detail::minimum_jerk_duration(0.01, 0.25, 0.25) ==
        Approx(std::sqrt(5.773502691896258 * 0.01 / 0.25)));
}

TEST_CASE("minimum-jerk pose: endpoints, twist by finite differences, shortest rotation",
          "[door_trajectory]") {
  const Pose from{Vec3(0.5, -0.2, 1.3), vamm::from_euler_xyz(0.2, -0.4, 1.0)};
  const Pose to{Vec3(1.9, 0.1, 1.0), vamm::from_euler_xyz(-kPi / 2, kPi / 2, -kPi / 2)};
  const double duration = 3.0;
  const auto sample = [&](double t, Pose& pose, Twist& twist) {
    return vamm::minimum_jerk_pose(from, to, t, duration, pose, twist);
  };
  Pose pose;
  Twist twist;
  REQUIRE(sample(0.0, pose, twist) == vamm::Status::Ok);
  CHECK((pose.position - from.position).norm() < 1e-12);
  CHECK(rotation_angle(pose.orientation, from.orientation) < 1e-9);
  CHECK(twist.norm() == 0.0);
  sample(duration, pose, twist);
  CHECK((pose.position - to.position).norm() < 1e-12);
  CHECK(rotation_angle(pose.orientation, to.orientation) < 1e-9);
  CHECK(twist.norm() == 0.0);
  for (const double t : {0.3, 1.1, 1.5, 2.2, 2.9}) {
    sample(t, pose, twist);
    CHECK((twist - finite_difference(sample, t)).norm() < 1e-7);
    CHECK(std::abs(pose.orientation.norm() - 1.0) < 1e-12);
  }
  // The total turn is the angle between the end orientations, no more (the short way).
  const double turn = rotation_angle(to.orientation, from.orientation);
  double integrated = 0.0;
  for (int i = 0; i < 3000; ++i) {
    sample((i + 0.5) * duration / 3000, pose, twist);
    integrated += twist.tail<3>().norm() * duration / 3000;
  }
  CHECK(integrated == Approx(turn).epsilon(1e-6));
  const Pose bad{Vec3(std::nan(""), 0, 0), from.orientation};
  CHECK(vamm::minimum_jerk_pose(bad, to, 1.0, duration, pose, twist) == vamm::Status::NonFiniteInput);
  CHECK(twist.norm() == 0.0);
}

TEST_CASE("pose blend: endpoints exact, twist by finite differences to second order in the rotation between",
          "[door_trajectory]") {
  // Two swings of the grasp frame, about doors whose hinges are 3 cm apart and whose panels differ by
  // delta, blended over the swing's middle second.
  for (const double delta : {0.0, 0.01, 0.03}) {
    CAPTURE(delta);
    vamm::DoorParameters<double> other;
    other.hinge_position.x() += 0.03;
    other.yaw += delta;
    const vamm::Door<double> a_door, b_door(other);
    const auto swing = [](const vamm::Door<double>& door, double t, Pose& pose, Twist& twist) {
      const vamm::detail::MinimumJerk<double> theta = vamm::detail::minimum_jerk(t, 3.0);
      pose = door.grasp_pose(0.7, 0.7 * theta.progress);
      twist = door.grasp_twist(0.7, 0.7 * theta.progress, 0.0, 0.7 * theta.rate);
    };
    const auto sample = [&](double t, Pose& pose, Twist& twist) {
      Pose a, b;
      Twist a_twist, b_twist;
      swing(a_door, t, a, a_twist);
      swing(b_door, t, b, b_twist);
      vamm::blend_poses(a, a_twist, b, b_twist, vamm::detail::minimum_jerk(t - 1.0, 1.0), pose, twist);
      return vamm::Status::Ok;
    };
    Pose pose, a, b;
    Twist twist, a_twist, b_twist;
    sample(0.9, pose, twist);
    swing(a_door, 0.9, a, a_twist);
    CHECK((pose.position - a.position).norm() == 0.0);
    CHECK(rotation_angle(pose.orientation, a.orientation) < 1e-12);
    CHECK((twist - a_twist).norm() < 1e-15);
    sample(2.1, pose, twist);
    swing(b_door, 2.1, b, b_twist);
    CHECK((pose.position - b.position).norm() < 1e-15);
    CHECK(rotation_angle(pose.orientation, b.orientation) < 1e-12);
    CHECK((twist - b_twist).norm() < 1e-15);
    for (const double t : {1.1, 1.3, 1.5, 1.7, 1.9}) {
      sample(t, pose, twist);
      const Twist reference = finite_difference(sample, t);
      CHECK((twist.head<3>() - reference.head<3>()).norm() < 1e-7);
      CHECK((twist.tail<3>() - reference.tail<3>()).norm() < delta * delta * twist.tail<3>().norm() + 1e-7);
    }
  }
}

TEST_CASE("insertion: from the pre-grasp pose straight along the push direction onto the grasp",
          "[door_trajectory]") {
  const Trajectory trajectory{vamm::Door<double>()};
  const double duration = trajectory.parameters().insert_duration;
  const Pose grasp = trajectory.grasp_pose();
  const Pose pregrasp = trajectory.pregrasp_pose();
  CHECK((grasp.position - pregrasp.position - 0.1 * Vec3::UnitX()).norm() < 1e-12);
  Pose pose;
  Twist twist;
  for (int i = 0; i <= 20; ++i) {
    trajectory.insertion(duration * i / 20.0, pose, twist);
    CHECK((pose.position - pregrasp.position).cross(Vec3::UnitX()).norm() < 1e-12);  // on the line
    CHECK(rotation_angle(pose.orientation, grasp.orientation) < 1e-9);
  }
  trajectory.insertion(duration, pose, twist);
  CHECK((pose.position - grasp.position).norm() < 1e-12);
  CHECK(twist.norm() == 0.0);
}

TEST_CASE("press arc: about the lever axis, ending at the throw angle, twist by finite differences",
          "[door_trajectory]") {
  const vamm::Door<double> door;
  const Trajectory trajectory{door};
  const double duration = trajectory.parameters().press_duration;
  const auto sample = [&](double t, Pose& pose, Twist& twist) {
    return trajectory.door_arc(t, -1.0, pose, twist);
  };
  Pose pose;
  Twist twist;
  for (int i = 0; i <= 30; ++i) {
    const double t = duration * i / 30.0;
    REQUIRE(sample(t, pose, twist) == vamm::Status::Ok);
    CHECK(distance_to_line(pose.position, door.lever_axis_point(), door.lever_axis()) ==
          Approx(0.1).margin(1e-12));
    if (i > 0 && i < 30) CHECK((twist - finite_difference(sample, t)).norm() < 1e-7);
  }
  sample(duration, pose, twist);
  CHECK(twist.norm() == 0.0);
  const Pose at_throw = door.grasp_pose(kPi / 4, 0.0);
  CHECK((pose.position - at_throw.position).norm() < 1e-12);
  CHECK(rotation_angle(pose.orientation, at_throw.orientation) < 1e-9);
  // The arc's angle, measured from the geometry alone: the angle between the lever arm's end positions.
  const Vec3 arm0 = door.grasp_position(0.0, 0.0) - door.lever_axis_point();
  const Vec3 arm1 = pose.position - door.lever_axis_point();
  CHECK(std::acos(arm0.dot(arm1) / (arm0.norm() * arm1.norm())) == Approx(kPi / 4).epsilon(1e-9));
  CHECK(trajectory.lever_profile(duration).progress == Approx(kPi / 4));
}

TEST_CASE("swing arc: about the hinge with the lever held down, twist by finite differences",
          "[door_trajectory]") {
  const vamm::Door<double> door;
  vamm::DoorTrajectoryParameters<double> p;
  p.swing_angle = 0.8;
  const Trajectory trajectory{door, p};
  const double press = p.press_duration;
  const auto sample = [&](double t, Pose& pose, Twist& twist) {
    return trajectory.door_arc(press + t, t, pose, twist);
  };
  const Vec3 held = door.grasp_position(kPi / 4, 0.0);
  const double radius = (held - door.hinge_position()).head<2>().norm();
  Pose pose;
  Twist twist;
  for (int i = 0; i <= 40; ++i) {
    const double t = p.swing_duration * i / 40.0;
    sample(t, pose, twist);
    CHECK(distance_to_line(pose.position, door.hinge_position(), door.hinge_axis()) ==
          Approx(radius).margin(1e-12));
    CHECK(pose.position.z() == Approx(held.z()).margin(1e-12));
    if (i > 0 && i < 40) CHECK((twist - finite_difference(sample, t)).norm() < 1e-7);
  }
  CHECK((pose.position - door.grasp_position(kPi / 4, 0.8)).norm() < 1e-12);
  CHECK(twist.norm() == 0.0);
  // The swing turns the gripper about the hinge axis by the door angle.
  const Eigen::Quaterniond expected =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Vec3::UnitZ())) * door.grasp_orientation(kPi / 4, 0.0);
  CHECK(rotation_angle(pose.orientation, expected) < 1e-9);
}

TEST_CASE("velocity is continuous where the pieces meet, also when the swing starts mid-press",
          "[door_trajectory]") {
  const Trajectory trajectory{vamm::Door<double>()};
  const double press = trajectory.parameters().press_duration;
  Pose pose, before, after;
  Twist twist, twist_before, twist_after;
  // insertion end == press start: both at rest at the grasp pose.
  trajectory.insertion(trajectory.parameters().insert_duration, before, twist_before);
  trajectory.door_arc(0.0, -1.0, after, twist_after);
  CHECK((before.position - after.position).norm() < 1e-12);
  CHECK(twist_before.norm() == 0.0);
  CHECK(twist_after.norm() == 0.0);
  // Swing started at 70 % of the press: the twist just before and just after the hand-over agree.
  const double start = 0.7 * press, h = 1e-7;
  trajectory.door_arc(start - h, -1.0, before, twist_before);
  trajectory.door_arc(start + h, h, after, twist_after);
  CHECK((twist_after - twist_before).norm() < 1e-5);
  CHECK(twist_before.norm() > 0.05);
  const auto overlapped = [&](double t, Pose& p, Twist& tw) {
    return trajectory.door_arc(start + t, t, p, tw);
  };
  for (const double t : {0.2, 0.5, 0.85, 2.0}) {
    overlapped(t, pose, twist);
    CHECK((twist - finite_difference(overlapped, t)).norm() < 1e-7);
  }
}

TEST_CASE("door trajectory: bad inputs and configurations", "[door_trajectory]") {
  const Trajectory trajectory{vamm::Door<double>()};
  Pose pose;
  Twist twist = Twist::Ones();
  CHECK(trajectory.door_arc(std::nan(""), 0.0, pose, twist) == vamm::Status::NonFiniteInput);
  CHECK(twist.norm() == 0.0);
  // A lever profile given directly (LeverRelease's) is checked alike.
  vamm::detail::MinimumJerk<double> lever;
  lever.rate = std::nan("");
  twist.setOnes();
  CHECK(trajectory.door_arc(lever, 0.0, pose, twist) == vamm::Status::NonFiniteInput);
  CHECK(twist.norm() == 0.0);
  vamm::DoorTrajectoryParameters<double> p;
  p.swing_angle = 2.0;  // past the 100 deg door stop
  CHECK_THROWS_WITH(Trajectory(vamm::Door<double>(), p), Catch::Contains("swing_angle"));
  p = vamm::DoorTrajectoryParameters<double>();
  p.press_duration = 0.0;
  CHECK(std::string(p.validate().field) == "press_duration");
  const vamm::DoorTrajectory<float> f{vamm::Door<float>()};
  vamm::Pose<float> pf;
  vamm::Twist<float> tf;
  CHECK(f.door_arc(1.0f, -1.0f, pf, tf) == vamm::Status::Ok);
  trajectory.door_arc(1.0, -1.0, pose, twist);
  CHECK((pf.position.cast<double>() - pose.position).norm() < 1e-5);
}
