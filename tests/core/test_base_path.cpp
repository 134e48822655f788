#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "vamm/base_path.hpp"

namespace {

using Vec2 = Eigen::Vector2d;
using Box = vamm::GroundBox<double>;
using Path = vamm::BasePath<double, 8>;
using Parameters = vamm::BasePathParameters<double>;

const double kPi = std::acos(-1.0);

Box box(double x, double y, double half_x, double half_y) {
  Box b;
  b.center = Vec2(x, y);
  b.half_extents = Vec2(half_x, half_y);
  return b;
}

// Distance between two axis-aligned rectangles, written independently of the planner: the gaps along
// each axis, combined.
double rectangle_gap(const Vec2& c1, const Vec2& h1, const Vec2& c2, const Vec2& h2) {
  const double gx = std::max(0.0, std::abs(c1.x() - c2.x()) - h1.x() - h2.x());
  const double gy = std::max(0.0, std::abs(c1.y() - c2.y()) - h1.y() - h2.y());
  return std::hypot(gx, gy);
}

struct Scan {
  double min_clearance = std::numeric_limits<double>::infinity();
  double max_speed = 0.0;
  double max_acceleration = 0.0;
  double max_velocity_error = 0.0;  // sampled velocity against finite differences of positions
  double min_y = std::numeric_limits<double>::infinity();
  double max_y = -std::numeric_limits<double>::infinity();
};

// Samples the timed path densely (1 ms) and measures it from outside.
Scan scan(const Path& path, const Vec2& footprint) {
  Scan s;
  const double h = 1e-6;
  Vec2 p = Vec2::Zero(), v, p_ahead = Vec2::Zero(), p_behind = Vec2::Zero(), v_ahead, v_behind;
  for (double t = -0.5; t <= path.duration() + 0.5; t += 1e-3) {
    path.sample(t, p, v);
    path.sample(t + h, p_ahead, v_ahead);
    path.sample(t - h, p_behind, v_behind);
    s.max_velocity_error = std::max(s.max_velocity_error, (v - (p_ahead - p_behind) / (2 * h)).norm());
    s.max_acceleration = std::max(s.max_acceleration, ((v_ahead - v_behind) / (2 * h)).norm());
    s.max_speed = std::max(s.max_speed, v.norm());
    s.min_y = std::min(s.min_y, p.y());
    s.max_y = std::max(s.max_y, p.y());
    for (int k = 0; k < path.obstacle_count(); ++k) {
      const Box& b = path.obstacle(k);
      s.min_clearance = std::min(s.min_clearance, rectangle_gap(p, footprint, b.center, b.half_extents));
    }
  }
  return s;
}

}  // namespace

TEST_CASE("base path without obstacles: one minimum-jerk leg within the speed and acceleration bounds",
          "[base_path]") {
  Path path;
  const Vec2 start(0.0, 0.0), goal(1.15, 0.28);
  REQUIRE(path.plan(start, goal) == vamm::PlanStatus::Ok);
  REQUIRE(path.waypoint_count() == 2);
  const double length = (goal - start).norm();
  CHECK(path.length() == Approx(length));
  // Independent timing: the peak speed of a minimum-jerk move is 15/8 L/T, its peak acceleration
  // 10/sqrt(3) L/T^2; the planner takes the shorter T that keeps both under 0.25.
  const double expected =
      std::max(15.0 / 8.0 * length / 0.25, std::sqrt(10.0 / std::sqrt(3.0) * length / 0.25));
  CHECK(path.duration() == Approx(expected));
  const Scan s = scan(path, path.parameters().footprint_half_extents);
  CHECK(s.max_speed <= 0.25 + 1e-9);
  CHECK(s.max_acceleration <= 0.25 + 1e-4);
  CHECK(s.max_velocity_error < 1e-6);
  CHECK(std::isinf(path.minimum_clearance()));
  Vec2 p = Vec2::Zero(), v;
  path.sample(0.0, p, v);
  CHECK((p - start).norm() == 0.0);
  CHECK(v.norm() == 0.0);
  path.sample(path.duration(), p, v);
  CHECK((p - goal).norm() < 1e-12);
  CHECK(v.norm() == 0.0);
}

TEST_CASE("base path around one box: the shortest way past its corners (analytic length)", "[base_path]") {
  Parameters p;
  p.footprint_half_extents = Vec2::Zero();
  p.clearance_margin = 0.0;
  Path path(p);
  REQUIRE(path.add_obstacle(box(1.0, 0.0, 0.2, 0.2)) == vamm::PlanStatus::Ok);
  REQUIRE(path.plan(Vec2(0.0, 0.0), Vec2(2.0, 0.0)) == vamm::PlanStatus::Ok);
  // Start -> corner (0.8, +-0.2) -> corner (1.2, +-0.2) -> goal.
  CHECK(path.length() == Approx(2.0 * std::hypot(0.8, 0.2) + 0.4).margin(1e-3));
  CHECK(path.waypoint_count() == 4);
  CHECK(path.minimum_clearance() >= 0.0);
  CHECK(path.minimum_clearance() < 1e-3);
}

TEST_CASE("Fig. 13 layout and the two shifted obstacles: clearance kept everywhere, the detour side flips",
          "[base_path]") {
  // Start at the origin, stop 1.6 m ahead and 0.28 m to the left; a 0.3 m box in between, shifted by
  // 0.4 m in +y from one scenario to the next (Sec. 4.3, Fig. 15).
  const Vec2 start(0.0, 0.0), goal(1.6, 0.28);
  const double obstacle_y[3] = {-0.35, 0.05, 0.45};
  for (int scenario = 0; scenario < 3; ++scenario) {
    CAPTURE(scenario);
    Path path;
    path.add_obstacle(box(0.8, obstacle_y[scenario], 0.15, 0.15));
    REQUIRE(path.plan(start, goal) == vamm::PlanStatus::Ok);
    const double margin = path.parameters().clearance_margin;
    const Scan s = scan(path, path.parameters().footprint_half_extents);
    CHECK(s.min_clearance >= margin - 1e-9);
    CHECK(path.minimum_clearance() >= margin - 1e-9);
    CHECK(path.minimum_clearance() == Approx(s.min_clearance).margin(2e-4));
    CHECK(s.max_speed <= 0.25 + 1e-9);
    CHECK(s.max_acceleration <= 0.25 + 1e-4);
    CHECK(s.max_velocity_error < 1e-6);
    // Every via point is passed at rest, and the path ends at the goal at rest.
    Vec2 p = Vec2::Zero(), v;
    for (int i = 0; i < path.segment_count(); ++i) {
      path.sample(path.segment_start_time(i), p, v);
      CHECK((p - path.waypoint(i)).norm() < 1e-12);
      CHECK(v.norm() < 1e-12);
    }
    path.sample(path.duration() + 1.0, p, v);
    CHECK((p - goal).norm() < 1e-12);
    CHECK(v.norm() == 0.0);
    // The straight line would hit the box: the path is a real detour.
    CHECK(path.length() > (goal - start).norm() + 1e-3);
    if (scenario < 2) {
      CHECK(s.max_y > obstacle_y[scenario] + 0.15 + 0.30 + margin - 1e-6);  // passes on the +y side
    } else {
      CHECK(s.min_y < obstacle_y[scenario] - 0.15 - 0.30 - margin + 1e-6);  // passes on the -y side
    }
  }
}

TEST_CASE("base path among random boxes: never closer than the margin (checked densely)", "[base_path]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> position(0.3, 2.7), size(0.05, 0.3);
  int planned = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Path path;
    for (int k = 0; k < 4; ++k)
      path.add_obstacle(box(position(rng), position(rng) - 1.5, size(rng), size(rng)));
    const vamm::PlanStatus status = path.plan(Vec2(-0.8, 0.0), Vec2(3.8, 0.2), 0.3);
    if (status != vamm::PlanStatus::Ok) {
      CHECK(status == vamm::PlanStatus::NoPath);
      continue;
    }
    ++planned;
    const Scan s = scan(path, path.footprint_extent());
    CHECK(s.min_clearance >= path.parameters().clearance_margin - 1e-9);
    CHECK(path.minimum_clearance() >= path.parameters().clearance_margin - 1e-9);
  }
  CHECK(planned > 20);
}

TEST_CASE("footprint bounding box follows the planned yaw", "[base_path]") {
  Path path;
  REQUIRE(path.plan(Vec2(0, 0), Vec2(1, 0), kPi / 2) == vamm::PlanStatus::Ok);
  CHECK((path.footprint_extent() - Vec2(0.30, 0.36)).norm() < 1e-12);
  REQUIRE(path.plan(Vec2(0, 0), Vec2(1, 0), kPi / 4) == vamm::PlanStatus::Ok);
  CHECK((path.footprint_extent() - Vec2::Constant(0.66 / std::sqrt(2.0))).norm() < 1e-12);
}

TEST_CASE("base path failures are reported and keep the previous plan", "[base_path]") {
  Path path;
  REQUIRE(path.plan(Vec2(0, 0), Vec2(1, 0)) == vamm::PlanStatus::Ok);
  path.add_obstacle(box(1.0, 0.0, 0.1, 0.1));
  CHECK(path.plan(Vec2(0, 0), Vec2(1, 0)) == vamm::PlanStatus::GoalBlocked);
  CHECK(path.plan(Vec2(1.2, 0), Vec2(3, 0)) == vamm::PlanStatus::StartBlocked);
  CHECK(path.plan(Vec2(std::nan(""), 0), Vec2(3, 0)) == vamm::PlanStatus::NonFiniteInput);
  CHECK(path.waypoint_count() == 2);
  CHECK((path.waypoint(1) - Vec2(1, 0)).norm() == 0.0);
  // Four walls around the start: no way out.
  path.clear_obstacles();
  path.add_obstacle(box(0.0, 1.5, 2.0, 0.1));
  path.add_obstacle(box(0.0, -1.5, 2.0, 0.1));
  path.add_obstacle(box(1.9, 0.0, 0.1, 2.0));
  path.add_obstacle(box(-1.9, 0.0, 0.1, 2.0));
  CHECK(path.plan(Vec2(0, 0), Vec2(4, 0)) == vamm::PlanStatus::NoPath);
  CHECK(path.add_obstacle(box(0.0, 0.0, -0.1, 0.1)) == vamm::PlanStatus::InvalidObstacle);
  vamm::BasePath<double, 1> small;
  CHECK(small.add_obstacle(box(0, 0, 0.1, 0.1)) == vamm::PlanStatus::Ok);
  CHECK(small.add_obstacle(box(1, 0, 0.1, 0.1)) == vamm::PlanStatus::TooManyObstacles);
  Vec2 p = Vec2::Zero(), v = Vec2::Ones();
  const Path unplanned;
  CHECK(unplanned.sample(0.0, p, v) == vamm::Status::InvalidConfiguration);
  CHECK(v.norm() == 0.0);
  Parameters bad;
  bad.max_speed = 0.0;
  CHECK(std::string(bad.validate().field) == "max_speed");
  CHECK_THROWS_WITH(Path(bad), Catch::Contains("max_speed"));
}

TEST_CASE("float base path agrees with double", "[base_path]") {
  vamm::BasePath<float, 2> f;
  Path d;
  f.add_obstacle(vamm::GroundBox<float>{Eigen::Vector2f(0.8f, -0.35f), Eigen::Vector2f(0.15f, 0.15f)});
  d.add_obstacle(box(0.8, -0.35, 0.15, 0.15));
  REQUIRE(f.plan(Eigen::Vector2f(0, 0), Eigen::Vector2f(1.6f, 0.28f)) == vamm::PlanStatus::Ok);
  REQUIRE(d.plan(Vec2(0, 0), Vec2(1.6, 0.28)) == vamm::PlanStatus::Ok);
  CHECK(f.length() == Approx(d.length()).epsilon(1e-5));
}
