// Heap use inside log_manipulability() is forbidden below through Eigen's runtime allocation check.
// eigen_assert must stay live in Release builds, or the allocation check below would be compiled out.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vamm/chain.hpp"
#include "vamm/gen3.hpp"
#include "vamm/manipulability.hpp"

namespace {

using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// A five-joint chain with two prismatic joints among three revolute ones, at skewed origins and axes.
vamm::ChainXd mixed_chain() {
  std::vector<vamm::ChainJoint<double>> joints(5);
  const double origins[5][6] = {{0.0, 0.0, 0.2, 0.0, 0.0, 0.0},
                                {0.1, 0.0, 0.3, 0.3, -0.2, 0.1},
                                {0.0, 0.25, 0.0, -0.4, 0.0, 0.5},
                                {0.2, -0.1, 0.1, 0.0, 0.6, 0.0},
                                {0.0, 0.0, 0.15, 0.2, 0.1, -0.3}};
  const Eigen::Vector3d axes[5] = {{0, 0, 1}, {1, 0.2, 0}, {0.3, 1, 0.1}, {0, 0.5, 1}, {1, 0, 0.4}};
  for (std::size_t i = 0; i < joints.size(); ++i) {
    const double* o = origins[i];
    joints[i].origin = vamm::transform_from_xyz_rpy(o[0], o[1], o[2], o[3], o[4], o[5]);
    joints[i].axis = axes[i];
    joints[i].type = i == 1 || i == 3 ? vamm::JointType::Prismatic : vamm::JointType::Revolute;
  }
  return vamm::ChainXd(joints, vamm::transform_from_xyz_rpy(0.05, 0.0, 0.1, 0.0, 0.0, 0.0));
}

template <typename Chain_>
Jacobian jacobian_at(Chain_& chain, const Eigen::VectorXd& q) {
  REQUIRE(chain.update(q) == vamm::Status::Ok);
  return chain.jacobian();
}

// The reference value from the singular values: 1/2 log det(J J^T + l^2 I) = sum_i 1/2 log(s_i^2 + l^2)
// over J's six singular values (J has at least six columns here).
double log_manipulability_from_svd(const Jacobian& jacobian, double damping) {
  const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(jacobian).singularValues();
  double sum = 0;
  for (int i = 0; i < 6; ++i) sum += 0.5 * std::log(sigma(i) * sigma(i) + damping * damping);
  return sum;
}

double value_of(const Jacobian& jacobian, double damping) {
  double value = std::numeric_limits<double>::quiet_NaN();
  REQUIRE(vamm::log_manipulability(jacobian, damping, value) == vamm::Status::Ok);
  return value;
}

Eigen::VectorXd random_configuration(std::mt19937& rng, int joints) {
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  Eigen::VectorXd q(joints);
  for (int i = 0; i < joints; ++i) q(i) = u(rng);
  return q;
}

}  // namespace

TEST_CASE("dJ/dq from J's own columns matches central differences of the chain's Jacobian") {
  std::mt19937 rng(7);
  const double h = 1e-6;
  auto check_chain = [&](auto chain, int joints) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = random_configuration(rng, joints);
      const Jacobian jacobian = jacobian_at(chain, q);
      for (int i = 0; i < joints; ++i) {
        Eigen::VectorXd plus = q, minus = q;
        plus(i) += h;
        minus(i) -= h;
        const Jacobian numeric = (jacobian_at(chain, plus) - jacobian_at(chain, minus)) / (2 * h);
        for (int c = 0; c < joints; ++c) {
          INFO("joint " << i << ", column " << c);
          CHECK((vamm::jacobian_column_derivative(jacobian, i, c) - numeric.col(c)).norm() < 1e-7);
        }
      }
    }
  };
  SECTION("Gen3, revolute joints") { check_chain(vamm::gen3_chain<double>(), 7); }
  SECTION("a chain mixing prismatic and revolute joints") { check_chain(mixed_chain(), 5); }
}

TEST_CASE("log-manipulability equals the sum of log(sigma^2 + lambda^2) / 2 over J's singular values") {
  auto chain = vamm::gen3_chain<double>();
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const Jacobian jacobian = jacobian_at(chain, random_configuration(rng, 7));
    for (const double damping : {0.0, 0.01, 0.1}) {
      INFO("trial " << trial << ", lambda " << damping);
      const double reference = log_manipulability_from_svd(jacobian, damping);
      CHECK(value_of(jacobian, damping) == Approx(reference).epsilon(1e-10));
    }
  }
}

TEST_CASE("the closed-form gradient matches central differences of the log-manipulability") {
  std::mt19937 rng(11);
  const double h = 1e-6;
  auto check_chain = [&](auto chain, int joints, double damping) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = random_configuration(rng, joints);
      Eigen::VectorXd gradient(joints);
      double value = 0;
      REQUIRE(vamm::log_manipulability(jacobian_at(chain, q), damping, value, gradient) == vamm::Status::Ok);
      for (int i = 0; i < joints; ++i) {
        Eigen::VectorXd plus = q, minus = q;
        plus(i) += h;
        minus(i) -= h;
        const double forward = value_of(jacobian_at(chain, plus), damping);
        const double numeric = (forward - value_of(jacobian_at(chain, minus), damping)) / (2 * h);
        INFO("trial " << trial << ", joint " << i << ", lambda " << damping);
        CHECK(gradient(i) == Approx(numeric).margin(1e-6 * (1 + std::abs(numeric))));
      }
    }
  };
  SECTION("Gen3, undamped") { check_chain(vamm::gen3_chain<double>(), 7, 0.0); }
  SECTION("Gen3, damped") { check_chain(vamm::gen3_chain<double>(), 7, 0.05); }
  // Five joints: J J^T has rank 5 at most, so only the damped measure exists there.
  SECTION("mixed chain, damped") { check_chain(mixed_chain(), 5, 0.05); }
}

TEST_CASE("near the Gen3's wrist alignment the gradient turns joint 6 away from it") {
  // q6 = 0 aligns joints 5 and 7; the measure falls toward it, so its gradient points away on each side.
  auto chain = vamm::gen3_chain<double>();
  Eigen::VectorXd q = vamm::gen3_q0<double>();
  for (const double q6 : {-0.05, 0.05}) {
    q(5) = q6;
    Eigen::VectorXd gradient(7);
    double value = 0;
    REQUIRE(vamm::log_manipulability(jacobian_at(chain, q), 0.01, value, gradient) == vamm::Status::Ok);
    INFO("q6 = " << q6 << ", gradient " << gradient.transpose());
    CHECK(gradient(5) * q6 > 0);
  }
}

TEST_CASE("log-manipulability refuses bad input, and damping keeps it finite at a singularity") {
  auto chain = vamm::gen3_chain<double>();
  const Jacobian straight = jacobian_at(chain, Eigen::VectorXd::Zero(7));  // straight up: singular
  Eigen::VectorXd gradient = Eigen::VectorXd::Constant(7, 3.0);
  double value = 42;
  CHECK(vamm::log_manipulability(straight, 0.0, value, gradient) == vamm::Status::NumericalFailure);
  CHECK(value == 42);
  CHECK(gradient.isZero(0));
  CHECK(vamm::log_manipulability(straight, -0.1, value) == vamm::Status::InvalidConfiguration);
  CHECK(vamm::log_manipulability(straight, std::numeric_limits<double>::quiet_NaN(), value) ==
        vamm::Status::NonFiniteInput);
  Jacobian bad = straight;
  bad(2, 3) = std::numeric_limits<double>::infinity();
  CHECK(vamm::log_manipulability(bad, 0.1, value, gradient) == vamm::Status::NonFiniteInput);
  CHECK(value == 42);

  // Damped: finite, and |dm/dq_i| <= |dJ/dq_i| / (2 lambda) (the Frobenius norm bounds the spectral one).
  const double damping = 0.05;
  REQUIRE(vamm::log_manipulability(straight, damping, value, gradient) == vamm::Status::Ok);
  CHECK(value == Approx(log_manipulability_from_svd(straight, damping)).epsilon(1e-10));
  for (int i = 0; i < 7; ++i) {
    Jacobian derivative(6, 7);
    for (int c = 0; c < 7; ++c) derivative.col(c) = vamm::jacobian_column_derivative(straight, i, c);
    CHECK(std::abs(gradient(i)) <= derivative.norm() / (2 * damping));
  }
}

TEST_CASE("log_manipulability allocates nothing, for a dynamic-size chain too, and float agrees") {
  auto fixed = vamm::gen3_chain<double>();
  REQUIRE(fixed.update(vamm::gen3_q0<double>()) == vamm::Status::Ok);
  const vamm::ChainXd dynamic = mixed_chain();
  Eigen::Matrix<double, 7, 1> fixed_gradient;
  Eigen::VectorXd dynamic_gradient(5);
  double fixed_value = 0, dynamic_value = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status fixed_status =
      vamm::log_manipulability(fixed.jacobian(), 0.01, fixed_value, fixed_gradient);
  const vamm::Status dynamic_status =
      vamm::log_manipulability(dynamic.jacobian(), 0.05, dynamic_value, dynamic_gradient);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(fixed_status == vamm::Status::Ok);
  CHECK(dynamic_status == vamm::Status::Ok);

  auto single = vamm::gen3_chain<float>();
  REQUIRE(single.update(vamm::gen3_q0<float>()) == vamm::Status::Ok);
  Eigen::Matrix<float, 7, 1> single_gradient;
  float single_value = 0;
  REQUIRE(vamm::log_manipulability(single.jacobian(), 0.01f, single_value, single_gradient) ==
          vamm::Status::Ok);
  CHECK(single_value == Approx(fixed_value).epsilon(1e-4));
  CHECK((single_gradient.cast<double>() - fixed_gradient).norm() < 1e-3 * (1 + fixed_gradient.norm()));
}
