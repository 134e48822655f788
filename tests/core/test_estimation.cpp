// eigen_assert must stay live in Release builds, or the allocation check below would be compiled out.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <string>

#include "vamm/estimation.hpp"

namespace {

using Estimator = vamm::WrenchEstimator<double, 7>;
using Jacobian = Estimator::Jacobian;
using JointVector = Estimator::JointVector;
using Wrench = Estimator::Wrench;

Estimator::Config unfiltered() {
  Estimator::Config config;
  config.cutoff_hz = 0.0;
  return config;
}

// A well-conditioned 6 x 7 Jacobian (a random matrix plus a dominant identity block).
Jacobian well_conditioned_jacobian() {
  Jacobian j = Jacobian::Random() * 0.3;
  j.leftCols<6>() += Eigen::Matrix<double, 6, 6>::Identity();
  return j;
}

double smallest_singular_value(const Jacobian& j) {
  Eigen::JacobiSVD<Jacobian> svd(j);
  return svd.singularValues()(5);
}

}  // namespace

TEST_CASE("the estimate inverts J^T f = tau_model - tau_measured exactly away from singularities") {
  Estimator estimator(unfiltered());
  const Jacobian j = well_conditioned_jacobian();
  Wrench applied;
  applied << 12.0, -3.5, 7.25, 0.4, -0.15, 0.9;
  const JointVector tau_model = JointVector::Random() * 10.0;
  const JointVector tau_measured = tau_model - j.transpose() * applied;

  REQUIRE(estimator.update(tau_measured, tau_model, j, 0.001) == vamm::Status::Ok);
  CHECK(estimator.damping() == 0.0);
  CHECK((estimator.wrench() - applied).norm() < 1e-10);
  CHECK((estimator.raw_wrench() - applied).norm() < 1e-10);
}

TEST_CASE("a push along +x gives a positive x force: the wrench the environment exerts on the robot") {
  // Joints 1-3 translate the tool along world x, y, z, joints 4-6 rotate it about them, joint 7 translates
  // along x again. The environment pushing the tool along +x with 5 N is held by the two x drives pulling
  // back: their torques are -5 N beyond what the (static, unloaded) model needs.
  Jacobian j = Jacobian::Zero();
  j.block<6, 6>(0, 0).setIdentity();
  j(0, 6) = 1.0;
  Estimator estimator(unfiltered());
  JointVector tau_measured = JointVector::Zero();
  tau_measured(0) = -5.0;
  tau_measured(6) = -5.0;
  REQUIRE(estimator.update(tau_measured, JointVector::Zero(), j, 0.001) == vamm::Status::Ok);
  CHECK(estimator.wrench()(0) == Approx(5.0).epsilon(1e-12));
  CHECK(estimator.wrench().tail<5>().norm() < 1e-12);
}

TEST_CASE("away from singularities sigma_min is a close upper bound of the SVD's and damping stays off") {
  Estimator::Config config = unfiltered();
  config.damping_threshold = 0.01;
  Estimator estimator(config);
  const Jacobian j = well_conditioned_jacobian();
  // Inverse iteration converges slowly when the smallest singular values are close, as here, but its
  // Rayleigh quotient never falls below lambda_min: away from the threshold it cannot trigger damping.
  for (int i = 0; i < 5; ++i)
    REQUIRE(estimator.update(JointVector::Zero(), JointVector::Zero(), j, 0.001) == vamm::Status::Ok);
  const double exact = smallest_singular_value(j);
  CHECK(estimator.sigma_min() >= exact - 1e-12);
  CHECK(estimator.sigma_min() <= 1.01 * exact);
  CHECK(estimator.damping() == 0.0);
}

TEST_CASE("near a singularity the damped solution equals (J J^T + lambda^2 I)^-1 J tau") {
  Estimator::Config config = unfiltered();
  config.damping_threshold = 0.05;
  config.max_damping = 0.1;
  Estimator estimator(config);
  // Scale one row's direction down so that sigma_min falls below the threshold.
  Jacobian j = well_conditioned_jacobian();
  Eigen::JacobiSVD<Jacobian> svd(j, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, 6, 1> singular = svd.singularValues();
  singular(5) = 0.02;
  j = svd.matrixU() * singular.asDiagonal() * svd.matrixV().leftCols<6>().transpose();

  const JointVector tau_model = JointVector::Random();
  const JointVector tau_measured = JointVector::Random();
  for (int i = 0; i < 5; ++i)
    REQUIRE(estimator.update(tau_measured, tau_model, j, 0.001) == vamm::Status::Ok);

  const double ratio = 0.02 / 0.05;
  const double lambda2 = (1.0 - ratio * ratio) * 0.1 * 0.1;
  CHECK(estimator.sigma_min() == Approx(0.02).epsilon(1e-8));
  CHECK(estimator.damping() == Approx(std::sqrt(lambda2)).epsilon(1e-8));
  const Eigen::Matrix<double, 6, 6> damped =
      j * j.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
  const Wrench expected = damped.inverse() * j * (tau_model - tau_measured);
  CHECK((estimator.wrench() - expected).norm() < 1e-9 * expected.norm());
}

TEST_CASE("an exactly singular Jacobian still gives a finite estimate with full damping") {
  Estimator::Config config = unfiltered();
  config.max_damping = 0.05;
  Estimator estimator(config);
  Jacobian j = well_conditioned_jacobian();
  j.row(5).setZero();
  REQUIRE(estimator.update(JointVector::Ones(), JointVector::Zero(), j, 0.001) == vamm::Status::Ok);
  CHECK(estimator.wrench().allFinite());
  CHECK(estimator.damping() == Approx(0.05).epsilon(1e-6));
  // The direction J cannot sense gets no estimate rather than an arbitrary one.
  CHECK(std::abs(estimator.wrench()(5)) < 1e-12);
}

TEST_CASE("the low-pass filter follows the analytic first-order step response") {
  Estimator::Config config;
  config.cutoff_hz = 5.0;
  Estimator estimator(config);
  const Jacobian j = well_conditioned_jacobian();
  const double dt = 0.001;
  REQUIRE(estimator.update(JointVector::Zero(), JointVector::Zero(), j, dt) == vamm::Status::Ok);
  Wrench step;
  step << 10.0, 0.0, -4.0, 0.0, 1.0, 0.0;
  const JointVector tau_model = j.transpose() * step;
  for (int n = 1; n <= 100; ++n) {
    REQUIRE(estimator.update(JointVector::Zero(), tau_model, j, dt) == vamm::Status::Ok);
    const double response = 1.0 - std::exp(-2.0 * double(EIGEN_PI) * 5.0 * n * dt);
    REQUIRE((estimator.wrench() - response * step).norm() < 1e-9);
  }
  CHECK((estimator.raw_wrench() - step).norm() < 1e-9);
}

TEST_CASE("non-finite input or a bad time step leaves the estimate untouched") {
  Estimator estimator(unfiltered());
  const Jacobian j = well_conditioned_jacobian();
  const JointVector tau = JointVector::Random();
  REQUIRE(estimator.update(JointVector::Zero(), tau, j, 0.001) == vamm::Status::Ok);
  const Wrench before = estimator.wrench();

  JointVector bad = tau;
  bad(3) = std::numeric_limits<double>::quiet_NaN();
  CHECK(estimator.update(bad, tau, j, 0.001) == vamm::Status::NonFiniteInput);
  CHECK(estimator.update(tau, bad, j, 0.001) == vamm::Status::NonFiniteInput);
  Jacobian bad_j = j;
  bad_j(2, 2) = std::numeric_limits<double>::infinity();
  CHECK(estimator.update(tau, tau, bad_j, 0.001) == vamm::Status::NonFiniteInput);
  CHECK(estimator.update(tau, tau, j, 0.0) == vamm::Status::InvalidTimeStep);
  CHECK(estimator.update(tau, tau, j, std::numeric_limits<double>::quiet_NaN()) ==
        vamm::Status::InvalidTimeStep);
  CHECK(estimator.wrench() == before);
}

TEST_CASE("a joint torque offset tared at one pose is removed at every other pose") {
  // Sensors reading each joint b_j high: tau_measured = tau_true + b. At rest with nothing touching the
  // tool the residual is -b; once that is the offset, J^T f = tau_model - tau_true holds at any pose.
  JointVector bias;
  bias << 0.2, -0.15, 0.1, -0.2, 0.02, -0.01, 0.015;
  const JointVector tau_model = JointVector::Random() * 10.0;
  Estimator estimator(unfiltered());
  const Jacobian at_rest = well_conditioned_jacobian();
  REQUIRE(estimator.update(tau_model + bias, tau_model, at_rest, 0.001) == vamm::Status::Ok);
  CHECK((estimator.residual() + bias).norm() < 1e-12);
  REQUIRE(estimator.set_torque_offset(estimator.residual()) == vamm::Status::Ok);
  estimator.reset();  // the offset is calibration: the filter's reset keeps it
  CHECK((estimator.torque_offset() + bias).norm() < 1e-12);

  Wrench tared_in_wrench_space_error = Wrench::Zero();
  for (int pose = 0; pose < 5; ++pose) {
    const Jacobian j = well_conditioned_jacobian();
    Wrench applied;
    applied << 4.0 * pose, -3.5, 7.25, 0.4, -0.15 * pose, 0.9;
    const JointVector tau_true = tau_model - j.transpose() * applied;
    REQUIRE(estimator.update(tau_true + bias, tau_model, j, 0.001) == vamm::Status::Ok);
    CHECK((estimator.wrench() - applied).norm() < 1e-10);
    CHECK((estimator.residual() - (tau_model - tau_true - bias)).norm() < 1e-12);
    // What a wrench tared at the rest pose would read instead: off by (J^T)^+ b at the two poses.
    const Wrench at_pose = (j * j.transpose()).ldlt().solve(j * (-bias));
    const Wrench at_tare = (at_rest * at_rest.transpose()).ldlt().solve(at_rest * (-bias));
    tared_in_wrench_space_error = tared_in_wrench_space_error.cwiseMax((at_pose - at_tare).cwiseAbs());
  }
  CHECK(tared_in_wrench_space_error.maxCoeff() > 1e-3);  // the alternative the offset avoids is not exact

  const JointVector before = estimator.torque_offset();
  JointVector bad = bias;
  bad(2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(estimator.set_torque_offset(bad) == vamm::Status::NonFiniteInput);
  CHECK(estimator.torque_offset() == before);
}

TEST_CASE("a tare at rest moves the filtered estimate at once, with no transient") {
  JointVector bias;
  bias << -0.2, 0.18, 0.05, 0.2, -0.02, 0.01, 0.02;
  const JointVector tau_model = JointVector::Random() * 10.0;
  const Jacobian j = well_conditioned_jacobian();
  Estimator estimator;  // 20 Hz low-pass
  for (int k = 0; k < 200; ++k)
    REQUIRE(estimator.update(tau_model + bias, tau_model, j, 0.001) == vamm::Status::Ok);
  REQUIRE(estimator.wrench().norm() > 0.05);  // the offsets read as a wrench
  REQUIRE(estimator.set_torque_offset(estimator.residual()) == vamm::Status::Ok);
  CHECK(estimator.wrench().norm() < 1e-12);
  CHECK(estimator.raw_wrench().norm() < 1e-12);
  // A push after the tare reads from zero along the exact first-order response.
  Wrench push;
  push << 3.0, 0.0, -2.0, 0.0, 0.1, 0.0;
  const double alpha = 1.0 - std::exp(-2.0 * double(EIGEN_PI) * 20.0 * 0.001);
  REQUIRE(estimator.update(tau_model + bias - j.transpose() * push, tau_model, j, 0.001) == vamm::Status::Ok);
  CHECK((estimator.wrench() - alpha * push).norm() < 1e-10);
}

TEST_CASE("an invalid configuration is rejected at construction, naming the field") {
  Estimator::Config config;
  config.cutoff_hz = -1.0;
  REQUIRE_FALSE(config.validate().valid());
  try {
    Estimator estimator(config);
    FAIL("the constructor accepted a negative cutoff");
  } catch (const vamm::Error& e) {
    CHECK(std::string(e.what()).find("cutoff_hz = -1") != std::string::npos);
  }
  config = Estimator::Config();
  config.max_damping = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::string(config.validate().field) == "max_damping");
}

TEST_CASE("update allocates nothing and the float instantiation agrees with double") {
  const Jacobian j = well_conditioned_jacobian();
  Wrench applied;
  applied << 1.0, 2.0, 3.0, 0.1, 0.2, 0.3;
  const JointVector tau_model = j.transpose() * applied;

  Estimator estimator;
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status status = estimator.update(JointVector::Zero(), tau_model, j, 0.001);
  Eigen::internal::set_is_malloc_allowed(true);
  REQUIRE(status == vamm::Status::Ok);

  vamm::WrenchEstimator<float, 7> single;
  REQUIRE(single.update(Eigen::Matrix<float, 7, 1>::Zero(), tau_model.cast<float>(), j.cast<float>(),
                        0.001f) == vamm::Status::Ok);
  CHECK((single.wrench().cast<double>() - applied).norm() < 1e-4);
}
