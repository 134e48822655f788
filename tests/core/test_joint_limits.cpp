// JointPositionLimits: the velocity bound towards a stop against its closed form (the braking speed
// sqrt(2 a d) and the one-cycle reach d / dt), and each validation failure by the field it names.
#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>

#include "vamm/error.hpp"
#include "vamm/joint_limits.hpp"

namespace {
using Limits = vamm::JointPositionLimits<double>;
constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string message(const vamm::Validation& v) { return vamm::Error(v).what(); }

Limits limits(double deceleration, double margin) {
  Limits l;
  l.deceleration = deceleration;
  l.margin = margin;
  return l;
}
}  // namespace

TEST_CASE("the speed towards a stop is the braking speed, capped by the distance one cycle covers") {
  const Limits l = limits(2.0, 0.1);
  CHECK(l.enabled());
  CHECK_FALSE(Limits{}.enabled());
  // Braking from v at a: it stops within v^2 / (2 a), so v = sqrt(2 a d) stops exactly at the margin.
  CHECK(l.approach_speed(0.25, 1e-3) == Approx(1.0).epsilon(1e-15));
  CHECK(l.approach_speed(0.125, 1e-3) == Approx(std::sqrt(0.5)).epsilon(1e-15));
  // Within 2 a dt^2 of the margin a cycle at sqrt(2 a d) would pass it: d / dt takes over.
  const double close = 1e-7;
  CHECK(l.approach_speed(close, 1e-3) == Approx(close / 1e-3));
  CHECK(close / 1e-3 < std::sqrt(2 * 2.0 * close));
  CHECK(l.approach_speed(0.0, 1e-3) == 0.0);
  CHECK(l.approach_speed(-0.2, 1e-3) == 0.0);  // past the margin: not towards the stop at all
  CHECK(l.approach_speed(kInfinity, 1e-3) == kInfinity);
}

TEST_CASE("velocity bounds of joints between stops, continuous joints unbounded") {
  const Limits l = limits(2.0, 0.1);
  const Eigen::Vector3d lower_stop(-1.0, -kInfinity, -2.0), upper_stop(1.0, kInfinity, 2.0);
  const Eigen::Vector3d q(0.4, 5.0, -1.95);  // joint 3 is inside its lower margin
  Eigen::Vector3d lower, upper;
  l.velocity_bounds(q, lower_stop, upper_stop, 1e-3, lower, upper);
  CHECK(upper(0) == Approx(std::sqrt(2 * 2.0 * 0.5)));  // 0.5 rad to the upper margin at 0.9
  CHECK(lower(0) == Approx(-std::sqrt(2 * 2.0 * 1.3)));  // 1.3 rad to the lower margin at -0.9
  CHECK(lower(1) == -kInfinity);
  CHECK(upper(1) == kInfinity);
  CHECK(lower(2) == 0.0);  // only away from the stop
  CHECK(upper(2) == Approx(std::sqrt(2 * 2.0 * 3.85)));
}

TEST_CASE("joint position limits are validated, naming the field") {
  CHECK(limits(2.0, 0.1).validate().valid());
  CHECK(message(limits(-1.0, 0.1).validate()) ==
        "vamm: joint_limits.deceleration = -1: must be finite and >= 0");
  CHECK(message(limits(kInfinity, 0.1).validate()) ==
        "vamm: joint_limits.deceleration = inf: must be finite and >= 0");
  CHECK(message(limits(2.0, -0.1).validate()) ==
        "vamm: joint_limits.margin = -0.1: must be finite and >= 0");
  CHECK(message(limits(2.0, std::nan("")).validate()) ==
        "vamm: joint_limits.margin = nan: must be finite and >= 0");
  const Eigen::Vector2d lower(-1.0, -0.2), upper(1.0, 0.2);
  CHECK(limits(2.0, 0.2).validate_for(lower, upper).valid());
  CHECK(message(limits(2.0, 0.25).validate_for(lower, upper)) ==
        "vamm: joint_limits.margin = 0.25: leaves no room between a joint's stops (2 margin > upper - "
        "lower)");
  CHECK(limits(0.0, 0.25).validate_for(lower, upper).valid());  // off: the stops are not used
}
