// eigen_assert must stay live in Release builds, or the allocation check below would be compiled out.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <catch2/catch.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "vamm/estimation.hpp"
#include "vamm/torque_sensitivity.hpp"

namespace {

using Calibration = vamm::TorqueSensitivityCalibration<double, 7>;
using Estimator = vamm::WrenchEstimator<double, 7>;
using JointVector = Calibration::JointVector;
using Jacobian = Calibration::Jacobian;
using Wrench = Calibration::Wrench;
using Reading = Calibration::RestReading;

const JointVector& true_sensitivity() {
  static const JointVector k = (JointVector() << 1.0, 1.018, 0.987, 1.012, 0.991, 1.004, 0.983).finished();
  return k;
}
const JointVector& sensor_offset() {
  static const JointVector b = (JointVector() << 0.15, -0.2, 0.1, 0.18, -0.02, 0.01, 0.015).finished();
  return b;
}

Jacobian well_conditioned_jacobian() {
  Jacobian j = Jacobian::Random() * 0.3;
  j.leftCols<6>() += Eigen::Matrix<double, 6, 6>::Identity();
  return j;
}

// A 2 kg mass 0.1 m off the tool point along world x: the wrench its weight exerts on the robot.
Wrench calibration_mass() {
  const Eigen::Vector3d force(0.0, 0.0, -2.0 * 9.81);
  const Eigen::Vector3d offset(0.1, 0.0, 0.0);
  Wrench w;
  w << force, offset.cross(force);
  return w;
}

// What the sensors read at one rest: k .* tau_true + b, plus `noise` per joint.
JointVector read(const JointVector& tau_true, const JointVector& noise = JointVector::Zero()) {
  return true_sensitivity().cwiseProduct(tau_true) + sensor_offset() + noise;
}

// One pose: the links' true gravity torques differ from the model's by `model_error` (the model's mass
// errors, the same with and without the load), and the load sags the arm, changing the gravity torques
// by `sag`, which the model sees at the sagged pose as well.
struct Pose {
  Jacobian jacobian;
  JointVector model_unloaded;
  JointVector model_error;
  JointVector sag;
};

Pose random_pose() {
  return Pose{well_conditioned_jacobian(), JointVector::Random() * 15.0, JointVector::Random() * 0.5,
              JointVector::Random() * 0.2};
}

void add(Calibration& calibration, const Pose& pose, const Wrench& load, const Wrench& true_load,
         const JointVector& noise_unloaded = JointVector::Zero(),
         const JointVector& noise_loaded = JointVector::Zero()) {
  const JointVector true_unloaded = pose.model_unloaded + pose.model_error;
  const JointVector true_loaded = true_unloaded + pose.sag - pose.jacobian.transpose() * true_load;
  const Reading unloaded{read(true_unloaded, noise_unloaded), pose.model_unloaded};
  const Reading loaded{read(true_loaded, noise_loaded), pose.model_unloaded + pose.sag};
  REQUIRE(calibration.add_pose(unloaded, loaded, pose.jacobian, load) == vamm::Status::Ok);
}

}  // namespace

TEST_CASE("a known load at a few poses recovers each sensor's sensitivity, the model's errors cancelling") {
  Calibration calibration;
  for (int i = 0; i < 4; ++i) add(calibration, random_pose(), calibration_mass(), calibration_mass());
  CHECK(calibration.poses() == 4);
  JointVector k = JointVector::Zero();
  REQUIRE(calibration.fit(k).valid());
  CHECK((k - true_sensitivity()).norm() < 1e-12);
  for (int joint = 0; joint < 7; ++joint) CHECK(calibration.identified(joint));
}

TEST_CASE("a joint the load does not turn keeps sensitivity 1 and is not identified") {
  // Joint 1 about the vertical: a weight has no moment about it, and the sag moves no gravity torque on it.
  Calibration calibration;
  for (int i = 0; i < 3; ++i) {
    Pose pose = random_pose();
    pose.jacobian.col(0) << 0.3, -0.2, 0.0, 0.0, 0.0, 1.0;  // a vertical revolute axis through the base
    pose.sag(0) = 0.0;
    const Wrench w = (Wrench() << 0.0, 0.0, -19.62, 0.0, 0.0, 0.0).finished();
    add(calibration, pose, w, w);
  }
  CHECK(calibration.load_torque()(0) < 1e-12);
  CHECK_FALSE(calibration.identified(0));
  CHECK(calibration.identified(1));
  JointVector k = JointVector::Zero();
  REQUIRE(calibration.fit(k).valid());
  CHECK(k(0) == 1.0);
  CHECK((k.tail<6>() - true_sensitivity().tail<6>()).norm() < 1e-12);
  CHECK_FALSE(calibration.identified(-1));
  CHECK_FALSE(calibration.identified(7));
}

TEST_CASE("with noisy readings the fit stays within a few of its standard errors") {
  // Each reading's error is the mean of 300 samples of 0.1 N m noise, 0.0058 N m; the difference of two
  // has sqrt(2) of it, and k_j's standard error is that over the root sum of squares of e_j.
  std::mt19937 random(7);
  std::normal_distribution<double> gaussian(0.0, 0.1 / std::sqrt(300.0));
  auto noise = [&] {
    JointVector n;
    for (int joint = 0; joint < 7; ++joint) n(joint) = gaussian(random);
    return n;
  };
  Calibration calibration;
  for (int i = 0; i < 6; ++i)
    add(calibration, random_pose(), calibration_mass(), calibration_mass(), noise(), noise());
  JointVector k = JointVector::Zero();
  REQUIRE(calibration.fit(k).valid());
  const JointVector standard_error =
      (std::sqrt(2.0) * 0.1 / std::sqrt(300.0)) * calibration.load_torque().cwiseInverse();
  CHECK(((k - true_sensitivity()).cwiseAbs() - 4.0 * standard_error).maxCoeff() < 0.0);
  CHECK((k - true_sensitivity()).cwiseAbs().maxCoeff() > 0.0);  // the noise did reach the fit
}

TEST_CASE("a wrong load fails the fit naming the joint and leaves the sensitivity as it was") {
  // The calibration believes in 2 kg while 2.5 kg hang on the tool: every k reads 25 % high.
  Calibration calibration;
  for (int i = 0; i < 3; ++i) {
    Pose pose = random_pose();
    pose.sag.setZero();  // so that the readings' change is exactly 1.25 k times the expected one
    add(calibration, pose, calibration_mass(), 1.25 * calibration_mass());
  }
  JointVector k = JointVector::Constant(0.5);
  const vamm::Validation v = calibration.fit(k);
  REQUIRE_FALSE(v.valid());
  CHECK(std::string(v.field) == "sensitivity of joint 1");
  CHECK(v.value == Approx(1.25 * true_sensitivity()(0)).epsilon(1e-9));
  CHECK(k == JointVector::Constant(0.5));
  CHECK(std::string(vamm::Error(v).what()).find("max_sensitivity_error") != std::string::npos);
}

TEST_CASE("non-finite readings are refused and change nothing; reset forgets the poses") {
  Calibration calibration;
  const Pose pose = random_pose();
  add(calibration, pose, calibration_mass(), calibration_mass());
  const JointVector before = calibration.load_torque();
  Reading bad{JointVector::Zero(), JointVector::Zero()};
  bad.measured(4) = std::numeric_limits<double>::quiet_NaN();
  const Reading good{JointVector::Zero(), JointVector::Zero()};
  CHECK(calibration.add_pose(bad, good, pose.jacobian, calibration_mass()) == vamm::Status::NonFiniteInput);
  CHECK(calibration.add_pose(good, bad, pose.jacobian, calibration_mass()) == vamm::Status::NonFiniteInput);
  Wrench bad_load = calibration_mass();
  bad_load(2) = std::numeric_limits<double>::infinity();
  CHECK(calibration.add_pose(good, good, pose.jacobian, bad_load) == vamm::Status::NonFiniteInput);
  for (double samples : {0.0, -2.0, std::numeric_limits<double>::quiet_NaN()}) {
    Reading no_samples = good;
    no_samples.samples = samples;
    CHECK(calibration.add_pose(no_samples, good, pose.jacobian, calibration_mass()) ==
          vamm::Status::NonFiniteInput);
  }
  CHECK(calibration.poses() == 1);
  CHECK(calibration.load_torque() == before);
  calibration.reset();
  CHECK(calibration.poses() == 0);
  CHECK(calibration.load_torque().isZero());
}

TEST_CASE("each pair weighs by the instants its readings average, as weighted least squares") {
  // Readings that disagree with k .* e (noise on the loaded one), so that the weights matter: the fit is
  // sum(w d e) / sum(w e^2) with w = 1 / (1/n_unloaded + 1/n_loaded), summed here independently.
  std::mt19937_64 random(21);
  std::normal_distribution<double> noise(0.0, 0.05);
  Calibration calibration;
  JointVector weighted_de = JointVector::Zero(), weighted_ee = JointVector::Zero();
  const double counts[3][2] = {{1.0, 1.0}, {300.0, 300.0}, {1.0, 50.0}};
  for (const auto& count : counts) {
    const Pose pose = random_pose();
    const JointVector true_unloaded = pose.model_unloaded + pose.model_error;
    const JointVector true_loaded = true_unloaded + pose.sag - pose.jacobian.transpose() * calibration_mass();
    const JointVector disagreement = JointVector::NullaryExpr([&] { return noise(random); });
    const Reading unloaded{read(true_unloaded), pose.model_unloaded, count[0]};
    const Reading loaded{read(true_loaded, disagreement), pose.model_unloaded + pose.sag, count[1]};
    REQUIRE(calibration.add_pose(unloaded, loaded, pose.jacobian, calibration_mass()) == vamm::Status::Ok);
    const JointVector e = loaded.model - unloaded.model - pose.jacobian.transpose() * calibration_mass();
    const JointVector d = loaded.measured - unloaded.measured;
    const double w = 1.0 / (1.0 / count[0] + 1.0 / count[1]);
    weighted_de += w * d.cwiseProduct(e);
    weighted_ee += w * e.cwiseAbs2();
  }
  JointVector k = JointVector::Zero();
  REQUIRE(calibration.fit(k).valid());
  CHECK((k - weighted_de.cwiseQuotient(weighted_ee)).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("an invalid calibration configuration is rejected at construction, naming the field") {
  Calibration::Config config;
  config.min_load_torque = 0.0;
  try {
    Calibration calibration(config);
    FAIL("the constructor accepted a zero min_load_torque");
  } catch (const vamm::Error& e) {
    CHECK(std::string(e.what()).find("min_load_torque = 0") != std::string::npos);
  }
  config = Calibration::Config();
  config.max_sensitivity_error = 1.0;
  CHECK(std::string(config.validate().field) == "max_sensitivity_error");
  config.max_sensitivity_error = std::numeric_limits<double>::quiet_NaN();
  CHECK(std::string(config.validate().field) == "max_sensitivity_error");
}

TEST_CASE("the estimator divides the sensitivity out: a tare after it makes the estimate exact at any pose") {
  // Readings k .* tau_true + b. Once k is divided out, the residual at rest is -b ./ k, the tare removes
  // it, and J^T f = tau_model - tau_true holds under any load; without k a 2 % error stays on the load.
  const JointVector tau_model = JointVector::Random() * 10.0;
  Estimator::Config config;
  config.cutoff_hz = 0.0;
  Estimator calibrated(config);
  Estimator uncalibrated(config);
  REQUIRE(calibrated.set_torque_sensitivity(true_sensitivity()).valid());
  CHECK(calibrated.torque_sensitivity() == true_sensitivity());
  for (Estimator* e : {&calibrated, &uncalibrated}) {
    REQUIRE(e->update(read(tau_model), tau_model, well_conditioned_jacobian(), 0.001) == vamm::Status::Ok);
    REQUIRE(e->set_torque_offset(e->residual()) == vamm::Status::Ok);
  }
  CHECK((calibrated.torque_offset() + sensor_offset().cwiseQuotient(true_sensitivity())).norm() < 1e-12);
  double uncalibrated_error = 0.0;
  for (int pose = 0; pose < 4; ++pose) {
    const Jacobian j = well_conditioned_jacobian();
    Wrench applied;
    applied << 10.0, -6.0 * pose, 8.0, 0.5, -0.3 * pose, 0.2;
    const JointVector tau_true = tau_model - j.transpose() * applied;
    REQUIRE(calibrated.update(read(tau_true), tau_model, j, 0.001) == vamm::Status::Ok);
    REQUIRE(uncalibrated.update(read(tau_true), tau_model, j, 0.001) == vamm::Status::Ok);
    CHECK((calibrated.wrench() - applied).norm() < 1e-10);
    uncalibrated_error = std::max(uncalibrated_error, (uncalibrated.wrench() - applied).norm());
  }
  CHECK(uncalibrated_error > 0.05);
}

TEST_CASE("a sensitivity change moves the filtered estimate at once, as a fresh estimate would read it") {
  const JointVector tau_model = JointVector::Random() * 10.0;
  const Jacobian j = well_conditioned_jacobian();
  Wrench applied;
  applied << 4.0, -2.0, 6.0, 0.2, 0.1, -0.3;
  const JointVector measured = read(tau_model - j.transpose() * applied);
  Estimator estimator;  // 20 Hz low-pass
  for (int n = 0; n < 2000; ++n) REQUIRE(estimator.update(measured, tau_model, j, 0.001) == vamm::Status::Ok);
  REQUIRE(estimator.set_torque_sensitivity(true_sensitivity()).valid());

  Estimator::Config unfiltered;
  unfiltered.cutoff_hz = 0.0;
  Estimator fresh(unfiltered);
  REQUIRE(fresh.set_torque_sensitivity(true_sensitivity()).valid());
  REQUIRE(fresh.update(measured, tau_model, j, 0.001) == vamm::Status::Ok);
  CHECK((estimator.raw_wrench() - fresh.wrench()).norm() < 1e-10);
  CHECK((estimator.wrench() - fresh.wrench()).norm() < 1e-10);
  CHECK((estimator.residual() - fresh.residual()).norm() < 1e-12);
  REQUIRE(estimator.update(measured, tau_model, j, 0.001) == vamm::Status::Ok);
  CHECK((estimator.wrench() - fresh.wrench()).norm() < 1e-10);  // no transient follows
}

TEST_CASE("a sensitivity that is not finite and positive is refused, naming it, and changes nothing") {
  Estimator estimator;
  const JointVector tau = JointVector::Random();
  REQUIRE(estimator.update(tau, JointVector::Zero(), well_conditioned_jacobian(), 0.001) == vamm::Status::Ok);
  const Wrench before = estimator.wrench();
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (double bad : {0.0, -1.0, kNaN, kInf}) {
    JointVector k = JointVector::Ones();
    k(3) = bad;
    const vamm::Validation v = estimator.set_torque_sensitivity(k);
    REQUIRE_FALSE(v.valid());
    CHECK(std::string(v.field) == "torque_sensitivity");
    CHECK(estimator.torque_sensitivity() == JointVector::Ones());
    CHECK(estimator.wrench() == before);
  }
}

TEST_CASE("calibrating allocates nothing and the float instantiation agrees with double") {
  const Pose pose = random_pose();
  const Reading unloaded{read(pose.model_unloaded), pose.model_unloaded};
  const Reading loaded{read(pose.model_unloaded - pose.jacobian.transpose() * calibration_mass()),
                       pose.model_unloaded};
  Calibration calibration;
  Estimator estimator;
  JointVector k = JointVector::Zero();
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status added = calibration.add_pose(unloaded, loaded, pose.jacobian, calibration_mass());
  const bool fitted = calibration.fit(k).valid();
  const bool set = estimator.set_torque_sensitivity(k).valid();
  const vamm::Status updated = estimator.update(loaded.measured, loaded.model, pose.jacobian, 0.001);
  Eigen::internal::set_is_malloc_allowed(true);
  REQUIRE(added == vamm::Status::Ok);
  REQUIRE(fitted);
  REQUIRE(set);
  REQUIRE(updated == vamm::Status::Ok);

  vamm::TorqueSensitivityCalibration<float, 7> single;
  using SingleReading = vamm::TorqueSensitivityCalibration<float, 7>::RestReading;
  REQUIRE(single.add_pose(SingleReading{unloaded.measured.cast<float>(), unloaded.model.cast<float>()},
                          SingleReading{loaded.measured.cast<float>(), loaded.model.cast<float>()},
                          pose.jacobian.cast<float>(), calibration_mass().cast<float>()) == vamm::Status::Ok);
  Eigen::Matrix<float, 7, 1> single_k = Eigen::Matrix<float, 7, 1>::Zero();
  REQUIRE(single.fit(single_k).valid());
  CHECK((single_k.cast<double>() - k).norm() < 1e-5);
}
