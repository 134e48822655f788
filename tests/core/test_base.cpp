#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <string>

#include "vamm/base.hpp"

namespace {

Eigen::Vector3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

}  // namespace

TEST_CASE("mecanum: G times the wheel-speed map is the identity") {
  const vamm::MecanumBased base(0.0759, 0.319, 0.2755);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d q_b = random_pose(rng);
    Eigen::Matrix<double, 4, 3> inverse_map;
    for (int k = 0; k < 3; ++k) inverse_map.col(k) = base.inputs_from_rates(q_b, Eigen::Vector3d::Unit(k));
    CHECK((base.G(q_b) * inverse_map - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    const Eigen::Vector3d rates = random_pose(rng);
    CHECK((base.G(q_b) * base.inputs_from_rates(q_b, rates) - rates).norm() < 1e-12);
  }
}

TEST_CASE("mecanum: the wheel map is REFERENCE section 4's H and G its pseudo-inverse rotated") {
  const double r = 0.0475, lx = 0.228, ly = 0.158;
  const vamm::MecanumBased base(r, lx, ly);
  // H acting on (wz, vx, vy), written as in the reference; the model orders body rates (vx, vy, wz).
  Eigen::Matrix<double, 4, 3> h_reference;
  h_reference << -(lx + ly), 1, -1, lx + ly, 1, 1, lx + ly, 1, -1, -(lx + ly), 1, 1;
  h_reference /= r;
  Eigen::Matrix3d reorder;  // (vx, vy, wz) -> (wz, vx, vy)
  reorder << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  CHECK((base.inputs_from_body_rates_matrix() - h_reference * reorder).norm() < 1e-12);
  const Eigen::Matrix<double, 3, 4> h_pinv = h_reference.completeOrthogonalDecomposition().pseudoInverse();
  CHECK((base.body_rates_from_inputs_matrix() - reorder.transpose() * h_pinv).norm() < 1e-12);

  const double theta = 0.7;
  Eigen::Matrix3d rz = Eigen::Matrix3d::Identity();
  rz.topLeftCorner<2, 2>() << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  CHECK((base.G(Eigen::Vector3d(1.0, -2.0, theta)) - rz * reorder.transpose() * h_pinv).norm() < 1e-12);
}

TEST_CASE("mecanum: wheel speeds found are the minimum-norm ones (orthogonal to the null space)") {
  const vamm::MecanumBased base(0.05, 0.25, 0.2);
  const Eigen::Vector4d null_direction(1, 1, -1, -1);  // all rollers spinning against each other
  const Eigen::Vector3d q_b(0.3, 0.1, -1.2);
  CHECK(base.G(q_b).lazyProduct(null_direction).norm() < 1e-14);
  const Eigen::Vector4d u = base.inputs_from_rates(q_b, Eigen::Vector3d(0.4, -0.2, 0.3));
  CHECK(std::abs(u.dot(null_direction)) < 1e-12);
}

TEST_CASE("mecanum: equal wheel speeds drive straight ahead along the heading at r u") {
  const vamm::MecanumBased base(0.1, 0.3, 0.2);
  const double theta = 0.5;
  const Eigen::Vector3d rates = base.G(Eigen::Vector3d(0, 0, theta)) * Eigen::Vector4d::Constant(2.0);
  CHECK(rates.isApprox(Eigen::Vector3d(0.2 * std::cos(theta), 0.2 * std::sin(theta), 0.0), 1e-12));
}

TEST_CASE("differential drive cannot move sideways") {
  const vamm::DifferentialDriveBased base(0.1, 0.25);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector3d q_b = random_pose(rng);
    const Eigen::Vector2d u = random_pose(rng).head<2>();
    const Eigen::Vector3d rates = base.G(q_b) * u;
    const double lateral = -std::sin(q_b(2)) * rates(0) + std::cos(q_b(2)) * rates(1);
    CHECK(std::abs(lateral) < 1e-12);
  }
  // A purely sideways request is not reachable: the least-squares wheel speeds are zero.
  const double theta = 0.3;
  const Eigen::Vector3d sideways(-std::sin(theta), std::cos(theta), 0.0);
  CHECK(base.inputs_from_rates(Eigen::Vector3d(0, 0, theta), sideways).norm() < 1e-12);
}

TEST_CASE("differential drive: G matches REFERENCE section 4 and the inverse map is least squares") {
  const double r = 0.08, d = 0.2;
  const vamm::DifferentialDriveBased base(r, d);
  const Eigen::Vector3d q_b(0.4, -0.3, 1.1);
  const double c = std::cos(q_b(2)), s = std::sin(q_b(2));
  Eigen::Matrix<double, 3, 2> expected;
  expected << r / 2 * c, r / 2 * c, r / 2 * s, r / 2 * s, -r / (2 * d), r / (2 * d);
  CHECK((base.G(q_b) - expected).norm() < 1e-14);

  const Eigen::Vector3d rates(0.3, -0.7, 0.9);
  const Eigen::Vector2d reference = expected.colPivHouseholderQr().solve(rates);
  CHECK((base.inputs_from_rates(q_b, rates) - reference).norm() < 1e-12);
  // Feasible rates are reproduced exactly: spin in place at 1 rad/s.
  const Eigen::Vector2d spin = base.inputs_from_rates(q_b, Eigen::Vector3d(0, 0, 1.0));
  CHECK(spin.isApprox(Eigen::Vector2d(-d / r, d / r), 1e-12));
}

TEST_CASE("omni base: G is the planar rotation and the inverse map undoes it") {
  const vamm::OmniBased base;
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector3d q_b = random_pose(rng);
    const Eigen::Vector3d rates = random_pose(rng);
    CHECK((base.G(q_b) * base.inputs_from_rates(q_b, rates) - rates).norm() < 1e-12);
    CHECK((base.G(q_b).transpose() * base.G(q_b) - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  }
}

TEST_CASE("invalid base dimensions are rejected naming the field") {
  CHECK_THROWS_WITH(vamm::MecanumBased(0.0, 0.3, 0.2), Catch::Contains("wheel_radius = 0"));
  CHECK_THROWS_WITH(vamm::MecanumBased(0.05, -0.3, 0.2), Catch::Contains("half_length"));
  CHECK_THROWS_WITH(vamm::MecanumBased(0.05, 0.0, 0.0), Catch::Contains("half_length + half_width"));
  CHECK_THROWS_WITH(vamm::DifferentialDriveBased(0.05, std::nan("")), Catch::Contains("half_track"));
  CHECK_THROWS_AS(vamm::DifferentialDriveBased(-0.05, 0.2), std::invalid_argument);
}

TEST_CASE("the base models instantiate for float") {
  const vamm::MecanumBase<float> mecanum(0.05f, 0.25f, 0.2f);
  const Eigen::Vector3f q_b(0.1f, 0.2f, 0.3f);
  const Eigen::Vector3f rates(0.5f, -0.1f, 0.2f);
  CHECK((mecanum.G(q_b) * mecanum.inputs_from_rates(q_b, rates) - rates).norm() < 1e-5f);
  const vamm::DifferentialDriveBase<float> differential(0.05f, 0.2f);
  CHECK(differential.G(q_b).rows() == 3);
  CHECK(vamm::OmniBase<float>().inputs_from_rates(q_b, rates).norm() == Approx(rates.norm()));
}
