// The hinge from the path of a held point, against circles known beforehand: analytic arcs, the door
// geometry's own grasp path about its hinge, and the same with noise.
// eigen_assert must stay live in Release builds, or the allocation check below would be compiled out.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "vamm/door.hpp"
#include "vamm/hinge_estimator.hpp"

namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> on_circle(const Eigen::Vector2d& center, double radius, double angle) {
  return (center + radius * Eigen::Vector2d(std::cos(angle), std::sin(angle))).cast<Scalar>();
}

}  // namespace

TEST_CASE("points on a circle give its centre and radius, ready once they span min_arc") {
  const Eigen::Vector2d center(2.2, 0.7);
  const double radius = 0.707, start = -2.0;
  vamm::HingeEstimatorConfig<double> every_sample;
  every_sample.min_spacing = 0.0;  // the samples are 1.2 mm apart
  vamm::HingeEstimator<double> estimator(every_sample);
  for (int k = 0; k <= 400; ++k) {
    const double swept = 40.0 * kDegree * k / 400;
    REQUIRE(estimator.add(on_circle<double>(center, radius, start + swept)) == vamm::Status::Ok);
    if (swept < 2.0 * kDegree) {  // a shorter arc is too close to a line to fit (off_a_line)
      CHECK_FALSE(estimator.ready());
      continue;
    }
    CHECK(estimator.center().isApprox(center, 1e-9));
    CHECK(estimator.radius() == Approx(radius).epsilon(1e-9));
    CHECK(estimator.arc() == Approx(swept).epsilon(1e-9));
    const double travel = 2.0 * radius * std::sin(swept / 2);  // the chord, 0.18 m at 15 degrees
    if (std::abs(swept - 15.0 * kDegree) > 1e-9)  // at the threshold itself rounding decides
      CHECK(estimator.ready() == (swept >= 15.0 * kDegree && travel >= 0.05));
  }
  CHECK(estimator.rms_distance() < 1e-7);  // the residual from the sums: their rounding, sqrt(eps) r
  CHECK(estimator.center_error() < 1e-6);
  CHECK(estimator.samples() == 401);
}

TEST_CASE("the door's grasp point swung about its hinge gives the hinge, whatever the lever's angle") {
  const vamm::Door<double> door{vamm::DoorParameters<double>()};
  for (double lever : {0.0, 0.7}) {
    vamm::HingeEstimator<double> estimator;
    for (int k = 0; k <= 200; ++k)
      REQUIRE(estimator.add(door.grasp_position(lever, 0.7 * k / 200).head<2>()) == vamm::Status::Ok);
    INFO("lever " << lever);
    CHECK((estimator.center() - door.hinge_position().head<2>()).norm() < 1e-9);
    CHECK(estimator.radius() ==
          Approx((door.grasp_position(lever, 0.0) - door.hinge_position()).head<2>().norm()).epsilon(1e-9));
    CHECK(estimator.arc() == Approx(0.7).epsilon(1e-9));
  }
}

TEST_CASE("noise on a 40 degree arc moves the fit within the geometric fit's own spread, as it reports") {
  // 0.5 mm (1 sigma) per axis on 101 samples of a 0.7 m radius, 40 degree arc (4.9 mm apart). The
  // reference spread is the geometric least-squares fit's to first order: sigma^2 (J^T J)^-1, J the
  // distances' Jacobian with respect to (centre, radius) on the true circle, rows [-(p - c) / r, -1].
  // Kasa's fit is that fit to first order: every one of 10 seeds stays within 4 of its sigmas, and the
  // centre's standard error it reports from its own residual is that sigma.
  const Eigen::Vector2d center(-0.4, 1.3);
  const double radius = 0.7;
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  for (int k = 0; k <= 100; ++k) {
    const double angle = 40.0 * kDegree * k / 100;
    const Eigen::Vector3d row(-std::cos(angle), -std::sin(angle), -1.0);
    information += row * row.transpose();
  }
  const Eigen::Matrix3d unit_covariance = information.inverse();
  for (double sigma : {0.5e-3, 2e-3}) {
    const double center_sigma = sigma * std::sqrt(unit_covariance(0, 0) + unit_covariance(1, 1));
    const double radius_sigma = sigma * std::sqrt(unit_covariance(2, 2));
    for (unsigned seed = 0; seed < 10; ++seed) {
      std::mt19937 random(seed);
      std::normal_distribution<double> noise(0.0, sigma);
      vamm::HingeEstimatorConfig<double> every_sample;
      every_sample.min_spacing = 0.0;
      vamm::HingeEstimator<double> estimator(every_sample);
      for (int k = 0; k <= 100; ++k) {
        const Eigen::Vector2d p = on_circle<double>(center, radius, 40.0 * kDegree * k / 100);
        REQUIRE(estimator.add(p + Eigen::Vector2d(noise(random), noise(random))) == vamm::Status::Ok);
      }
      INFO("sigma " << sigma << ", seed " << seed << ", centre sigma " << center_sigma);
      CHECK(estimator.samples() == 101);
      CHECK((estimator.center() - center).norm() < 4.0 * center_sigma);
      CHECK(std::abs(estimator.radius() - radius) < 4.0 * radius_sigma);
      CHECK(estimator.center_error() == Approx(center_sigma).epsilon(0.3));
      // 2.7 mm of centre sigma at 0.5 mm of noise is within the 5 mm default; 11 mm at 2 mm is not.
      CHECK(estimator.ready() == (sigma < 1e-3));
      // The residual is the noise's radial part (1 sigma), less the three fitted parameters.
      CHECK(estimator.rms_distance() == Approx(sigma * std::sqrt(98.0 / 101.0)).epsilon(0.2));
    }
  }
}

TEST_CASE("a straight path or a point at rest is no circle, and spacing skips the repeats") {
  vamm::HingeEstimator<double> line;
  for (int k = 0; k < 50; ++k)
    REQUIRE(line.add(Eigen::Vector2d(0.01 * k, 0.5 - 0.02 * k)) == vamm::Status::Ok);
  CHECK_FALSE(line.ready());
  CHECK(line.radius() == 0.0);

  vamm::HingeEstimator<double> at_rest;
  for (int k = 0; k < 50; ++k)
    REQUIRE(at_rest.add(Eigen::Vector2d(1.0, 2.0 + 1e-4 * (k % 2))) == vamm::Status::Ok);
  CHECK(at_rest.samples() == 1);
  CHECK_FALSE(at_rest.ready());
}

TEST_CASE("a point jittering in place fits a small circle of its own, and min_travel refuses it") {
  // A tool held on a handle that has not yet moved: a 3 mm circle traced twice, 2.3 mm steps.
  vamm::HingeEstimator<double> estimator;
  for (int k = 0; k <= 15; ++k)
    REQUIRE(estimator.add(on_circle<double>(Eigen::Vector2d(1.5, 0.2), 0.003, 0.8 * k)) == vamm::Status::Ok);
  CHECK(estimator.radius() == Approx(0.003).epsilon(1e-6));
  CHECK(estimator.arc() >= 15.0 * kDegree);
  CHECK_FALSE(estimator.ready());
  vamm::HingeEstimatorConfig<double> no_travel;
  no_travel.min_travel = 0.0;
  vamm::HingeEstimator<double> unguarded(no_travel);
  for (int k = 0; k <= 15; ++k) unguarded.add(on_circle<double>(Eigen::Vector2d(1.5, 0.2), 0.003, 0.8 * k));
  CHECK(unguarded.ready());  // the negative control: the arc alone would take it
}

TEST_CASE("a non-finite point returns its status and changes nothing") {
  vamm::HingeEstimator<double> estimator;
  for (int k = 0; k <= 100; ++k) estimator.add(on_circle<double>(Eigen::Vector2d(1, 1), 0.8, 0.5 * k / 100));
  const Eigen::Vector2d center = estimator.center();
  const double radius = estimator.radius(), arc = estimator.arc();
  const int samples = estimator.samples();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(estimator.add(Eigen::Vector2d(nan, 1.0)) == vamm::Status::NonFiniteInput);
  CHECK(estimator.add(Eigen::Vector2d(1.0, std::numeric_limits<double>::infinity())) ==
        vamm::Status::NonFiniteInput);
  CHECK(estimator.center() == center);
  CHECK(estimator.radius() == radius);
  CHECK(estimator.arc() == arc);
  CHECK(estimator.samples() == samples);
  estimator.reset();
  CHECK(estimator.samples() == 0);
  CHECK_FALSE(estimator.ready());
}

TEST_CASE("a bad configuration throws at construction, naming the field") {
  vamm::HingeEstimatorConfig<double> config;
  config.min_arc = 0.0;
  CHECK_THROWS_WITH(vamm::HingeEstimator<double>(config), Catch::Contains("min_arc"));
  config = vamm::HingeEstimatorConfig<double>();
  config.min_travel = std::nan("");
  CHECK_THROWS_WITH(vamm::HingeEstimator<double>(config), Catch::Contains("min_travel"));
  config = vamm::HingeEstimatorConfig<double>();
  config.max_center_error = 0.0;
  CHECK_THROWS_WITH(vamm::HingeEstimator<double>(config), Catch::Contains("max_center_error"));
  config = vamm::HingeEstimatorConfig<double>();
  config.min_spacing = -1.0;
  CHECK_THROWS_WITH(vamm::HingeEstimator<double>(config), Catch::Contains("min_spacing"));
}

TEST_CASE("in float the fit holds to the float's resolution") {
  const Eigen::Vector2d center(2.2, 0.7);
  vamm::HingeEstimator<float> estimator;
  for (int k = 0; k <= 100; ++k)
    estimator.add(on_circle<float>(center, 0.707, -2.0 + 40.0 * kDegree * k / 100));
  CHECK(estimator.ready());
  CHECK((estimator.center().cast<double>() - center).norm() < 1e-4);
  CHECK(estimator.radius() == Approx(0.707).epsilon(1e-4));
}

TEST_CASE("add() allocates nothing") {
  vamm::HingeEstimator<double> estimator;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int k = 0; k <= 100; ++k) estimator.add(on_circle<double>(Eigen::Vector2d(0, 0), 0.7, 0.7 * k / 100));
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(estimator.ready());
}
