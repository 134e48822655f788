// The reference's cycle must not touch the heap: Eigen's runtime check is an eigen_assert, so assertions
// stay on here (a forbidden allocation aborts the executable, failing the test).
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <cmath>

#include "pose_finite_difference.hpp"
#include "vamm/valve_trajectory.hpp"

namespace {

using Vec3 = Eigen::Vector3d;
using Pose = vamm::Pose<double>;
using Twist = vamm::Twist<double>;
using Trajectory = vamm::ValveTrajectory<double>;

using vamm::testing::finite_difference;

double rotation_angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return vamm::quat_log(vamm::error_quaternion(a, b)).norm();
}

}  // namespace

TEST_CASE("valve trajectory: the insertion runs along the stem onto the rim, from rest to rest",
          "[valve_trajectory]") {
  const Trajectory trajectory{vamm::Valve<double>()};
  const auto insertion = [&](double t, Pose& pose, Twist& twist) {
    return trajectory.insertion(t, pose, twist);
  };
  Pose pose;
  Twist twist;
  REQUIRE(insertion(0.0, pose, twist) == vamm::Status::Ok);
  CHECK(pose.position.isApprox(Vec3(0.75, 0.0, 1.175), 1e-12));  // 0.1 m out along s = -x, toward the robot
  CHECK(twist.norm() == Approx(0.0).margin(1e-15));
  REQUIRE(insertion(2.0, pose, twist) == vamm::Status::Ok);
  CHECK(pose.position.isApprox(trajectory.grasp_pose().position, 1e-12));
  CHECK(rotation_angle(pose.orientation, trajectory.grasp_pose().orientation) < 1e-12);
  for (double t = 0.1; t < 2.0; t += 0.3) {
    REQUIRE(insertion(t, pose, twist) == vamm::Status::Ok);
    CHECK((twist - finite_difference(insertion, t)).norm() < 1e-7);
    CHECK(twist.tail<3>().norm() == Approx(0.0).margin(1e-15));  // the gripper does not turn on the way in
  }
}

TEST_CASE("valve trajectory: the turn carries the grasp frame about the stem by turn_angle",
          "[valve_trajectory]") {
  vamm::ValveParameters<double> valve;
  valve.yaw = 2.8;
  valve.grasp_angle = -0.4;
  vamm::ValveTrajectoryParameters<double> parameters;
  parameters.turn_angle = -2.0;  // closing
  parameters.turn_duration = 5.0;
  const Trajectory trajectory{vamm::Valve<double>(valve), parameters};
  const vamm::Valve<double>& v = trajectory.valve();
  const auto turn = [&](double t, Pose& pose, Twist& twist) { return trajectory.turn(t, pose, twist); };
  Pose pose;
  Twist twist;
  REQUIRE(turn(0.0, pose, twist) == vamm::Status::Ok);
  CHECK(pose.position.isApprox(trajectory.grasp_pose().position, 1e-12));
  CHECK(twist.norm() == Approx(0.0).margin(1e-15));
  REQUIRE(turn(5.0, pose, twist) == vamm::Status::Ok);
  CHECK(twist.norm() == Approx(0.0).margin(1e-15));
  // The end: the start turned by -2 rad about the stem line, and the angle read back from the frame.
  const Eigen::AngleAxisd closing(-2.0, v.stem_axis());
  const Vec3 start_from_hub = trajectory.grasp_pose().position - v.hub_position();
  CHECK(pose.position.isApprox(v.hub_position() + closing * start_from_hub, 1e-12));
  CHECK(v.valve_angle_held(pose.orientation) == Approx(-2.0));
  for (double t = 0.2; t < 5.0; t += 0.4) {
    REQUIRE(turn(t, pose, twist) == vamm::Status::Ok);
    CHECK((twist - finite_difference(turn, t)).norm() < 1e-7);
  }
  CHECK(trajectory.total_duration() == Approx(7.0));
}

TEST_CASE("valve trajectory: bad parameters throw naming them; a non-finite time commands rest",
          "[valve_trajectory]") {
  vamm::ValveTrajectoryParameters<double> parameters;
  parameters.turn_angle = 0.0;
  CHECK_THROWS_WITH(Trajectory(vamm::Valve<double>(), parameters), Catch::Contains("turn_angle"));
  parameters.turn_angle = 3.5;
  CHECK_THROWS_WITH(Trajectory(vamm::Valve<double>(), parameters), Catch::Contains("turn_angle = 3.5"));
  parameters = {};
  parameters.turn_duration = -1.0;
  CHECK_THROWS_WITH(Trajectory(vamm::Valve<double>(), parameters), Catch::Contains("turn_duration"));
  parameters = {};
  parameters.pregrasp_distance = std::nan("");
  CHECK_THROWS_WITH(Trajectory(vamm::Valve<double>(), parameters), Catch::Contains("pregrasp_distance"));

  const Trajectory trajectory{vamm::Valve<double>()};
  Pose pose;
  Twist twist = Twist::Ones();
  CHECK(trajectory.turn(std::nan(""), pose, twist) == vamm::Status::NonFiniteInput);
  CHECK(twist.isZero());
  twist.setOnes();
  CHECK(trajectory.insertion(INFINITY, pose, twist) == vamm::Status::NonFiniteInput);
  CHECK(twist.isZero());
}

TEST_CASE("valve trajectory: insertion and turn are heap-free", "[valve_trajectory]") {
  const Trajectory trajectory{vamm::Valve<double>()};
  Pose pose;
  Twist twist;
  bool all_ok = true;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k <= 8000; ++k) {
    const double t = 0.001 * k;
    all_ok &= trajectory.insertion(t, pose, twist) == vamm::Status::Ok;
    all_ok &= trajectory.turn(t - 2.0, pose, twist) == vamm::Status::Ok;
  }
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(all_ok);
  CHECK(trajectory.valve().valve_angle_held(pose.orientation) == Approx(trajectory.parameters().turn_angle));
}
