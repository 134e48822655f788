#include <catch2/catch.hpp>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <string>

#include "vamm/joint_range.hpp"

namespace {

using Vector7 = Eigen::Matrix<double, 7, 1>;
constexpr double kInf = std::numeric_limits<double>::infinity();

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
  CHECK(std::string(empty.field) == "joint_range.lower size");
  CHECK(empty.value == 0.0);
  dynamic.lower = Eigen::VectorXd::Constant(7, -kInf);
  dynamic.upper = Eigen::VectorXd::Constant(6, kInf);
  CHECK(std::string(dynamic.validate_for(7).field) == "joint_range.upper size");
  dynamic.upper = Eigen::VectorXd::Constant(7, kInf);
  CHECK(dynamic.validate_for(7));
}
