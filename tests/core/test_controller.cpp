// Every Eigen assertion, including the one behind EIGEN_RUNTIME_NO_MALLOC, is counted (also in Release,
// where eigen_assert is otherwise compiled out), so a heap allocation inside step() is caught.
#include <atomic>
namespace {
std::atomic<int> eigen_assertion_failures{0};
}
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) ((x) ? (void)0 : (void)eigen_assertion_failures.fetch_add(1))

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <utility>

#include "vamm/base.hpp"
#include "vamm/controller.hpp"
#include "vamm/gains.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace {

using Gen3 = vamm::Chain<double, 7>;
using MecanumWmm = vamm::MobileManipulator<vamm::MecanumBased, Gen3>;
using FixedController = vamm::Controller<MecanumWmm, vamm::FixedGains<double>, 2>;
using Vector10 = Eigen::Matrix<double, 10, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

MecanumWmm mecanum_wmm() {
  return MecanumWmm(vamm::MecanumBased(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
                    vamm::mount_from_xyz_yaw(0.1, 0.0, 0.3, 0.0), 15.0);
}

Vector10 q0() {
  Vector10 q;
  q << 0.2, -0.1, 0.3, vamm::gen3_q0<double>();
  return q;
}

template <typename Model_>
vamm::Pose<double> ee_pose_at(Model_ model, const Eigen::VectorXd& q) {
  REQUIRE(model.update(q) == vamm::Status::Ok);
  return {model.ee_pose().translation(), Eigen::Quaterniond(model.ee_pose().linear())};
}

// The reference pseudo-inverse (never used by the library's hot path).
Eigen::MatrixXd reference_pinv(const Eigen::MatrixXd& a) {
  return a.completeOrthogonalDecomposition().pseudoInverse();
}

// One cycle of a controller held at rest on both references: the EE at x_e, the base at x_b, no wrench.
void step_held(FixedController& controller, const Vector10& q, const vamm::Pose<double>& x_e,
               const Eigen::Vector2d& x_b, double dt) {
  REQUIRE(controller.step(q, vamm::Wrenchd::Zero(), x_e, vamm::Twistd::Zero(), x_b, Eigen::Vector2d::Zero(),
                          dt) == vamm::Status::Ok);
}

// One held cycle, then q integrated along its command.
void advance_held(FixedController& controller, MecanumWmm& model, Vector10& q, const vamm::Pose<double>& x_e,
                  const Eigen::Vector2d& x_b, double dt) {
  step_held(controller, q, x_e, x_b, dt);
  REQUIRE(model.update(q) == vamm::Status::Ok);
  q += dt * model.coordinate_rates(controller.command());
}

// Held on both references the task velocities vanish and v = N v_0: it moves neither the EE nor the
// base's x, y.
void check_self_motion(MecanumWmm& model, const Vector10& q, const Eigen::VectorXd& v) {
  REQUIRE(model.update(q) == vamm::Status::Ok);
  CHECK((model.ee_jacobian() * v).norm() < 1e-9);
  CHECK((model.base_task_jacobian(vamm::leading_base_rows<2>()) * v).norm() < 1e-9);
}

// The commands of one cycle of the default controller and of one configured otherwise, on the same
// inputs: at q0, the EE reference 3 mm along x and the base reference offset and moving.
std::pair<Eigen::VectorXd, Eigen::VectorXd> default_and_configured(const FixedController::Config& config) {
  const Vector10 q = q0();
  const vamm::Pose<double> x_e = ee_pose_at(mecanum_wmm(), q);
  vamm::Pose<double> reference = x_e;
  reference.position.x() += 0.003;
  const Eigen::Vector2d base = q.head<2>() + Eigen::Vector2d(0.01, -0.02), rate(0.02, 0.0);
  FixedController plain(mecanum_wmm(), FixedController::Config{});
  FixedController configured(mecanum_wmm(), config);
  for (FixedController* controller : {&plain, &configured}) {
    controller->reset(x_e);
    REQUIRE(controller->step(q, vamm::Wrenchd::Zero(), reference, vamm::Twistd::Zero(), base, rate, 1e-3) ==
            vamm::Status::Ok);
  }
  return {plain.command(), configured.command()};
}

// A one-wheel cart on a rail along world x (a user-defined base model): q_b' = [0.1 u, 0, 0].
struct RailCart {
  using Scalar = double;
  static constexpr int kCoordinates = 3;
  static constexpr int kInputs = 1;
  vamm::Validation validate() const noexcept { return {}; }
  bool valid() const noexcept { return true; }
  template <typename D>
  Eigen::Matrix<double, 3, 1> G(const Eigen::MatrixBase<D>&) const noexcept {
    return Eigen::Vector3d(0.1, 0.0, 0.0);
  }
  template <typename D, typename E>
  Eigen::Matrix<double, 1, 1> inputs_from_rates(const Eigen::MatrixBase<D>&,
                                                const Eigen::MatrixBase<E>& rates) const noexcept {
    return Eigen::Matrix<double, 1, 1>(rates(0) / 0.1);
  }
};

}  // namespace

TEST_CASE("at rest on its references the controller commands nothing") {
  FixedController controller(mecanum_wmm(), FixedController::Config{});
  const vamm::Pose<double> x_e = ee_pose_at(mecanum_wmm(), q0());
  controller.reset(x_e);
  REQUIRE(controller.step(q0(), vamm::Wrenchd::Zero(), x_e, vamm::Twistd::Zero(), q0().head<2>(),
                          Eigen::Vector2d::Zero(), 1e-3) == vamm::Status::Ok);
  CHECK(controller.command().norm() < 1e-12);
  CHECK(controller.report().ee_error.norm() < 1e-12);
}

TEST_CASE("one cycle equals eq. 9 followed by eq. 6, built here from reference pseudo-inverses") {
  FixedController controller(mecanum_wmm(), FixedController::Config{});
  const vamm::Pose<double> start = ee_pose_at(mecanum_wmm(), q0());
  controller.reset(start);
  // References a little off the current state, with rates.
  vamm::Pose<double> reference = start;
  reference.position += Eigen::Vector3d(0.004, -0.002, 0.003);
  reference.orientation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d(1, 2, 3).normalized())) * start.orientation;
  Vector6 reference_twist;
  reference_twist << 0.02, 0.01, -0.01, 0.03, 0.0, -0.02;
  const Eigen::Vector2d base_reference = q0().head<2>() + Eigen::Vector2d(0.003, 0.001);
  const Eigen::Vector2d base_rate(0.01, -0.02);
  REQUIRE(controller.step(q0(), vamm::Wrenchd::Zero(), reference, reference_twist, base_reference, base_rate,
                          1e-3) == vamm::Status::Ok);

  // Eq. 9 with e_O the vector part of q_d q^-1 (short way), K_e = 40; base PD with K_b = 20.
  Eigen::Quaterniond delta = reference.orientation * start.orientation.inverse();
  if (delta.w() < 0) delta.coeffs() *= -1;
  Vector6 x_e;
  x_e << reference_twist.head<3>() + 40.0 * (reference.position - start.position),
      reference_twist.tail<3>() + 40.0 * delta.vec();
  const Eigen::Vector2d x_b = base_rate + 20.0 * (base_reference - q0().head<2>());

  MecanumWmm model = mecanum_wmm();
  REQUIRE(model.update(q0()) == vamm::Status::Ok);
  const Eigen::MatrixXd j = model.ee_jacobian();
  const Eigen::MatrixXd jb = model.base_task_jacobian(vamm::kBasePositionTask);
  const Eigen::MatrixXd j_pinv = reference_pinv(j);
  const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(11, 11) - j_pinv * j;
  const Eigen::VectorXd expected = j_pinv * x_e + reference_pinv(jb * n) * (x_b - jb * j_pinv * x_e);

  CHECK((controller.report().ee_task_velocity - x_e).norm() < 1e-12);
  CHECK((controller.report().base_task_velocity - x_b).norm() < 1e-12);
  CHECK(controller.report().resolution.ee.damping == 0.0);
  CHECK(controller.report().resolution.base.damping == 0.0);
  CHECK((controller.command() - expected).norm() < 1e-9 * expected.norm());
}

TEST_CASE("the default admittance parameters are the paper's presets") {
  CHECK(FixedController::Config{}.admittance.translational.stiffness.x() == 1600.0);
  CHECK(vamm::ControllerConfig<double, vamm::VariableGains<double>, 2>{}
            .admittance.nominal.translational.damping.x() == 800.0);
}

TEST_CASE("a push along +x moves the EE along +x to the admittance's static deflection f / K") {
  FixedController::Config config;
  FixedController controller(mecanum_wmm(), config);
  Vector10 q = q0();
  const vamm::Pose<double> start = ee_pose_at(mecanum_wmm(), q);
  controller.reset(start);
  vamm::Wrenchd push = vamm::Wrenchd::Zero();
  push(0) = 16.0;  // N, on the robot at the tool point
  const double dt = 1e-3;
  for (int k = 0; k < 10000; ++k) {
    REQUIRE(controller.step(q, push, start, vamm::Twistd::Zero(), q0().head<2>(), Eigen::Vector2d::Zero(),
                            dt) == vamm::Status::Ok);
    q += dt * controller.model().coordinate_rates(controller.command());
  }
  const vamm::Pose<double> end = ee_pose_at(mecanum_wmm(), q);
  const double stiffness = config.admittance.translational.stiffness.x();  // Table 2: 1600 N/m
  CHECK(end.position.x() - start.position.x() == Approx(16.0 / stiffness).epsilon(0.01));
  CHECK(std::abs(end.position.y() - start.position.y()) < 1e-5);
  CHECK(std::abs(end.position.z() - start.position.z()) < 1e-5);
  CHECK((q.head<2>() - q0().head<2>()).norm() < 1e-5);  // the base held its reference
}

TEST_CASE("the controller is generic over base models, including a user type, and over gain laws") {
  const auto arm = vamm::gen3_chain<double>();
  Vector10 q = q0();
  vamm::Wrenchd push = vamm::Wrenchd::Zero();
  push(1) = 10.0;

  SECTION("differential drive (9 inputs): base y cannot be commanded, the EE task still is met") {
    using Wmm = vamm::MobileManipulator<vamm::DifferentialDriveBased, Gen3>;
    using C = vamm::Controller<Wmm, vamm::VariableGains<double>, 2>;
    STATIC_REQUIRE(C::kInputs == 9);
    const Wmm wmm(vamm::DifferentialDriveBased(0.08, 0.25), arm);
    C controller(wmm, C::Config{});
    const vamm::Pose<double> x_e = ee_pose_at(wmm, q);
    controller.reset(x_e);
    vamm::Twistd twist = vamm::Twistd::Zero();
    twist(0) = 0.05;
    REQUIRE(controller.step(q, push, x_e, twist, q.head<2>() + Eigen::Vector2d(0, 0.01),
                            Eigen::Vector2d(0, 0.05), 1e-3) == vamm::Status::Ok);
    Wmm model = wmm;
    REQUIRE(model.update(q) == vamm::Status::Ok);
    CHECK((model.ee_jacobian() * controller.command() - controller.report().ee_task_velocity).norm() < 1e-9);
    CHECK(controller.report().resolution.base.damping > 0.0);  // J_b N is rank 1: eq. 5 damps
    // The variable law reacted to the push: stiffness below Table 2's (eq. 14).
    CHECK(controller.report().admittance_gains.translational.stiffness.y() < 1600.0);
    CHECK(controller.report().admittance_gains.translational.stiffness.y() ==
          controller.admittance().gains().translational.stiffness.y());
  }
  SECTION("omni base with the base pose (x, y, theta) held, energy-tank gains") {
    using Wmm = vamm::MobileManipulator<vamm::OmniBased, Gen3>;
    using C = vamm::Controller<Wmm, vamm::EnergyTankGains<double>, 3>;
    const Wmm wmm(vamm::OmniBased{}, arm);
    C controller(wmm, C::Config{});
    const vamm::Pose<double> x_e = ee_pose_at(wmm, q);
    controller.reset(x_e);
    REQUIRE(controller.step(q, push, x_e, vamm::Twistd::Zero(), q.head<3>(), Eigen::Vector3d::Zero(), 1e-3) ==
            vamm::Status::Ok);
    Wmm model = wmm;
    REQUIRE(model.update(q) == vamm::Status::Ok);
    const Eigen::Matrix<double, 3, 10> jb = model.base_task_jacobian(vamm::kBasePoseTask);
    CHECK((model.ee_jacobian() * controller.command() - controller.report().ee_task_velocity).norm() < 1e-9);
    CHECK((jb * controller.command() - controller.report().base_task_velocity).norm() < 1e-9);
    CHECK(controller.report().ee_task_velocity(1) > 0.0);  // yields along the push
  }
  SECTION("a user-defined rail cart, with a one-row base task (x)") {
    using Wmm = vamm::MobileManipulator<RailCart, Gen3>;
    using C = vamm::Controller<Wmm, vamm::FixedGains<double>, 1>;
    STATIC_REQUIRE(C::kInputs == 8);
    const Wmm wmm(RailCart{}, arm);
    C::Config config;
    config.base_damping = {0.0, 0.0};  // undamped, so that the base task is met exactly
    C controller(wmm, config);
    const vamm::Pose<double> x_e = ee_pose_at(wmm, q);
    controller.reset(x_e);
    REQUIRE(controller.step(q, vamm::Wrenchd::Zero(), x_e, vamm::Twistd::Zero(),
                            Eigen::Matrix<double, 1, 1>(q(0) + 0.01), Eigen::Matrix<double, 1, 1>::Zero(),
                            1e-3) == vamm::Status::Ok);
    // The cart moves along the rail at K_b * 0.01 = 0.2 m/s (2 wheel rad/s), the arm compensates.
    CHECK(controller.command()(0) == Approx(2.0).epsilon(1e-9));
    Wmm model = wmm;
    REQUIRE(model.update(q) == vamm::Status::Ok);
    CHECK((model.ee_jacobian() * controller.command()).norm() < 1e-9);
  }
}

TEST_CASE("a heading error is taken the short way round") {
  const double pi = 3.14159265358979323846;
  const Eigen::Vector3d desired(0.0, 0.0, pi - 0.1), actual(0.0, 0.0, -pi + 0.1);
  CHECK(vamm::base_task_error(vamm::kBasePoseTask, desired, actual)(2) == Approx(-0.2));
  // x and y are never wrapped.
  CHECK(vamm::base_task_error(vamm::kBasePositionTask, Eigen::Vector2d(7.0, 0.0),
                              Eigen::Vector2d(0.0, 0.0))(0) == 7.0);
}

TEST_CASE("bad input: error status, zero command, the admittance state untouched") {
  FixedController controller(mecanum_wmm(), FixedController::Config{});
  FixedController twin(mecanum_wmm(), FixedController::Config{});
  const vamm::Pose<double> x_e = ee_pose_at(mecanum_wmm(), q0());
  controller.reset(x_e);
  twin.reset(x_e);
  vamm::Wrenchd push = vamm::Wrenchd::Zero();
  push(2) = 5.0;
  const Eigen::Vector2d base = q0().head<2>(), rate = Eigen::Vector2d::Zero();
  REQUIRE(controller.step(q0(), push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3) == vamm::Status::Ok);
  REQUIRE(twin.step(q0(), push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3) == vamm::Status::Ok);

  vamm::Wrenchd bad = push;
  bad(4) = std::numeric_limits<double>::quiet_NaN();
  CHECK(controller.step(q0(), bad, x_e, vamm::Twistd::Zero(), base, rate, 1e-3) ==
        vamm::Status::NonFiniteInput);
  CHECK(controller.command().isZero(0.0));
  Vector10 bad_q = q0();
  bad_q(5) = std::numeric_limits<double>::infinity();
  CHECK(controller.step(bad_q, push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3) ==
        vamm::Status::NonFiniteInput);
  CHECK(controller.step(q0(), push, x_e, vamm::Twistd::Zero(), Eigen::Vector2d(std::nan(""), 0.0), rate,
                        1e-3) == vamm::Status::NonFiniteInput);
  CHECK(controller.step(q0(), push, x_e, vamm::Twistd::Zero(), base, rate, 0.0) ==
        vamm::Status::InvalidTimeStep);
  CHECK(controller.command().isZero(0.0));

  // The next good cycle is the one the twin, which never saw the bad input, computes.
  REQUIRE(controller.step(q0(), push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3) == vamm::Status::Ok);
  REQUIRE(twin.step(q0(), push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3) == vamm::Status::Ok);
  CHECK((controller.command() - twin.command()).norm() == 0.0);
}

TEST_CASE("arm conditioning climbs the arm's log-manipulability within the null space of both tasks") {
  // Hold the EE and base references at an asymmetric posture (at the symmetric q0 the swivel's gradient
  // vanishes): only the self-motion moves, up the measure.
  Vector10 q;
  q << 0.2, -0.1, 0.3, 0.3, 0.4, -0.3, 1.2, 0.2, 0.14, 0.1;
  // The reference measure from the singular values: sum_i 1/2 log(sigma_i^2 + lambda^2).
  auto svd_measure = [](const MecanumWmm& model, double damping) {
    const Eigen::VectorXd sigma = Eigen::JacobiSVD<Eigen::MatrixXd>(model.arm().jacobian()).singularValues();
    return 0.5 * (sigma.array().square() + damping * damping).log().sum();
  };
  MecanumWmm model = mecanum_wmm();
  REQUIRE(model.update(q) == vamm::Status::Ok);
  const vamm::Pose<double> x_e = ee_pose_at(model, q);
  const Eigen::Vector2d x_b = q.head<2>();

  FixedController::Config config;
  config.arm_conditioning.gain = 1.0;
  const double damping = config.arm_conditioning.damping;
  const double m_start = svd_measure(model, damping);
  FixedController controller(model, config);
  controller.reset(x_e);
  const double dt = 1e-3;
  step_held(controller, q, x_e, x_b, dt);
  const Eigen::VectorXd v = controller.command();
  CHECK(v.norm() > 1e-3);
  check_self_motion(model, q, v);
  CHECK(controller.report().arm_log_manipulability == Approx(m_start).epsilon(1e-10));
  // The measure's rate along v (central differences of the SVD measure) is positive.
  const Eigen::VectorXd rates = model.coordinate_rates(v);
  MecanumWmm ahead = model, behind = model;
  const double h = 1e-4;
  REQUIRE(ahead.update(q + h * rates) == vamm::Status::Ok);
  REQUIRE(behind.update(q - h * rates) == vamm::Status::Ok);
  CHECK(svd_measure(ahead, damping) - svd_measure(behind, damping) > 0);

  for (int k = 0; k < 3000; ++k) advance_held(controller, model, q, x_e, x_b, dt);
  REQUIRE(model.update(q) == vamm::Status::Ok);
  INFO("log-manipulability " << m_start << " -> " << svd_measure(model, damping));
  CHECK(svd_measure(model, damping) > m_start + 0.005);  // 0.010 measured
  const vamm::Pose<double> x_end = ee_pose_at(model, q);
  CHECK((x_end.position - x_e.position).norm() < 1e-6);
  CHECK(x_end.orientation.angularDistance(x_e.orientation) < 1e-6);
  CHECK((q.head<2>() - x_b).norm() < 1e-6);
}

TEST_CASE("the controller configuration is validated at construction, naming the field") {
  FixedController::Config config;
  config.ee_tracking_gain(3) = -1.0;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: ee_tracking_gain = -1: must be finite and > 0");
  config = FixedController::Config{};
  config.base_rows.rows[1] = 4;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: base_rows = 4: must index q_b = [x, y, theta] (0, 1 or 2)");
  config = FixedController::Config{};
  config.base_damping.threshold = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config), Catch::Contains("base_damping.threshold"));
  config = FixedController::Config{};
  config.admittance.translational.mass(0) = 0.0;
  CHECK_THROWS_AS(FixedController(mecanum_wmm(), config), vamm::Error);
  config = FixedController::Config{};
  config.arm_conditioning.gain = -1.0;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: arm_conditioning.gain = -1: must be finite and >= 0");
  config.arm_conditioning = {};
  config.arm_conditioning.damping = 0.0;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: arm_conditioning.damping = 0: must be finite and > 0");
}

TEST_CASE("step() allocates nothing for a fixed-size model") {
  using C = vamm::Controller<MecanumWmm, vamm::VariableGains<double>, 2>;
  C controller(mecanum_wmm(), C::Config{});
  const vamm::Pose<double> x_e = ee_pose_at(mecanum_wmm(), q0());
  controller.reset(x_e);
  vamm::Wrenchd push = vamm::Wrenchd::Zero();
  push(0) = 8.0;
  const Vector10 q = q0();
  const Eigen::Vector2d base = q.head<2>() + Eigen::Vector2d(0.01, 0.0), rate(0.01, 0.0);
  const int before = eigen_assertion_failures.load();
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status status = controller.step(q, push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(status == vamm::Status::Ok);
  CHECK(eigen_assertion_failures.load() == before);

  C::Config conditioned;
  conditioned.arm_conditioning.gain = 0.05;
  C conditioned_controller(mecanum_wmm(), conditioned);
  conditioned_controller.reset(x_e);
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status conditioned_status =
      conditioned_controller.step(q, push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(conditioned_status == vamm::Status::Ok);
  CHECK(conditioned_controller.report().resolution.secondary.scale > 0.0);
  CHECK(eigen_assertion_failures.load() == before);

  C::Config kept;
  kept.joint_range.lower(2) = 0.4;  // q0's joint 3 (0) is below it: the level acts
  kept.joint_range.gain = 2.0;
  kept.arm_conditioning.gain = 0.05;
  C kept_controller(mecanum_wmm(), kept);
  kept_controller.reset(x_e);
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status kept_status = kept_controller.step(q, push, x_e, vamm::Twistd::Zero(), base, rate, 1e-3);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(kept_status == vamm::Status::Ok);
  CHECK((kept_controller.command() - conditioned_controller.command()).norm() > 1e-6);
  CHECK(eigen_assertion_failures.load() == before);

  // Joint position limits with saturation in the null space, on a reference 5 cm away: the task speed
  // (40 x 0.05 m/s) is beyond the joints' limits, so inputs are held and the levels re-solved.
  C::Config held;
  held.joint_limits.deceleration = 2.0;
  held.joint_limits.margin = 0.1;
  held.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  C held_controller(mecanum_wmm(), held);
  held_controller.reset(x_e);
  vamm::Pose<double> far = x_e;
  far.position.x() += 0.05;
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status held_status = held_controller.step(q, push, far, vamm::Twistd::Zero(), base, rate, 1e-3);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(held_status == vamm::Status::Ok);
  CHECK(held_controller.report().resolution.held_inputs > 0);
  CHECK(eigen_assertion_failures.load() == before);
}

TEST_CASE("float instantiates and agrees with double") {
  using WmmF = vamm::MobileManipulator<vamm::MecanumBase<float>, vamm::Chain<float, 7>>;
  using CF = vamm::Controller<WmmF, vamm::FixedGains<float>, 2>;
  const WmmF wmm_f(vamm::MecanumBase<float>(0.0759f, 0.319f, 0.2755f), vamm::gen3_chain<float>(),
                   vamm::mount_from_xyz_yaw(0.1f, 0.0f, 0.3f, 0.0f), 15.0f);
  CF controller_f(wmm_f, CF::Config{});
  FixedController controller(mecanum_wmm(), FixedController::Config{});
  const vamm::Pose<double> x_e = ee_pose_at(mecanum_wmm(), q0());
  controller.reset(x_e);
  vamm::Pose<double> reference = x_e;
  reference.position.x() += 0.002;
  const vamm::Pose<float> reference_f{reference.position.cast<float>(), reference.orientation.cast<float>()};
  controller_f.reset(reference_f);
  REQUIRE(controller.step(q0(), vamm::Wrenchd::Zero(), reference, vamm::Twistd::Zero(), q0().head<2>(),
                          Eigen::Vector2d::Zero(), 1e-3) == vamm::Status::Ok);
  REQUIRE(controller_f.step(q0().cast<float>(), vamm::Wrench<float>::Zero(), reference_f,
                            vamm::Twist<float>::Zero(), Eigen::Vector2f(q0().head<2>().cast<float>()),
                            Eigen::Vector2f::Zero(), 1e-3f) == vamm::Status::Ok);
  CHECK((controller_f.command().cast<double>() - controller.command()).norm() <
        2e-3 * controller.command().norm());
}

TEST_CASE("a bad joint range is refused at the controller's construction, naming the field") {
  FixedController::Config config;
  config.joint_range.gain = 2.0;
  config.joint_range.lower(3) = 1.0;
  config.joint_range.upper(3) = 0.9;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: joint_range.lower = 1: must not exceed joint_range.upper");
  // A model of dynamic size needs one entry per arm joint once the range is on.
  using DynamicWmm = vamm::MobileManipulator<vamm::MecanumBased, vamm::ChainXd>;
  using DynamicController = vamm::Controller<DynamicWmm, vamm::FixedGains<double>, 2>;
  const Gen3 gen3 = vamm::gen3_chain<double>();
  const DynamicWmm dynamic_wmm(vamm::MecanumBased(0.0759, 0.319, 0.2755),
                               vamm::ChainXd(&gen3.joint(0), gen3.joints(), gen3.tool_offset()),
                               vamm::mount_from_xyz_yaw(0.1, 0.0, 0.3, 0.0), 15.0);
  DynamicController::Config dynamic;
  dynamic.joint_range.gain = 1.0;
  CHECK_THROWS_WITH(DynamicController(dynamic_wmm, dynamic),
                    "vamm: joint_range.lower size = 0: must equal the arm's joint count");
}

TEST_CASE("inside its range the joint-range level leaves eq. 6's command exactly as it is") {
  FixedController::Config config;
  config.joint_range.lower = q0().tail<7>().array() - 0.1;
  config.joint_range.upper = q0().tail<7>().array() + 0.1;
  config.joint_range.gain = 5.0;
  const auto [plain, kept] = default_and_configured(config);
  CHECK(plain.norm() > 1e-3);
  CHECK((kept - plain).norm() == 0.0);
}

TEST_CASE("a joint outside its preferred range returns to it within the null space of both tasks") {
  // At q0 joint 3 sits at 0 with its axis in line with joint 1's (q2 = 0): turning one against the other
  // is self-motion that neither task sees. A preferred range from 0.4 rad up pulls it there while the EE
  // and base references hold still.
  Vector10 q = q0();
  constexpr int kJoint3 = 5;  // its coordinate in q = [x, y, theta, q_m]
  constexpr double kLower = 0.4;
  const double start = q(kJoint3);
  REQUIRE(start < kLower);
  MecanumWmm model = mecanum_wmm();
  const vamm::Pose<double> x_e = ee_pose_at(model, q);
  const Eigen::Vector2d x_b = q.head<2>();
  FixedController::Config config;
  config.joint_range.lower(2) = kLower;
  config.joint_range.gain = 2.0;
  FixedController controller(model, config);
  controller.reset(x_e);
  const double dt = 1e-3;
  step_held(controller, q, x_e, x_b, dt);
  const Eigen::VectorXd v = controller.command();
  CHECK(v(4 + 2) > 0.0);  // v = [4 wheel speeds; arm joint speeds]: joint 3 moves up
  check_self_motion(model, q, v);
  CHECK(controller.report().resolution.secondary.scale == 1.0);

  double previous = start;
  for (int k = 0; k < 4000; ++k) {
    advance_held(controller, model, q, x_e, x_b, dt);
    // N is positive semi-definite, so joint 3's share of N v_0 never points away from the range, and
    // v_0 vanishes at its edge: the approach is monotone and never overshoots.
    REQUIRE(q(kJoint3) >= previous - 1e-12);
    REQUIRE(q(kJoint3) <= kLower + 1e-9);
    previous = q(kJoint3);
  }
  INFO("q3 " << start << " -> " << q(kJoint3));
  // 4 s at the time constant 1 / gain = 0.5 s, slowed by N's share of joint 3 (1/2 for two in-line axes).
  CHECK(q(kJoint3) > kLower - 0.25 * (kLower - start));
  const vamm::Pose<double> x_end = ee_pose_at(model, q);
  CHECK((x_end.position - x_e.position).norm() < 1e-6);
  CHECK(x_end.orientation.angularDistance(x_e.orientation) < 1e-6);
  CHECK((q.head<2>() - x_b).norm() < 1e-6);
}

namespace {

// The Gen3 with joint 4's lower stop moved up to `lower` [rad], so that a reach out drives it there.
MecanumWmm wmm_with_joint4_stop(double lower) {
  const Gen3 gen3 = vamm::gen3_chain<double>();
  Gen3::JointList joints;
  for (int i = 0; i < 7; ++i) joints[std::size_t(i)] = gen3.joint(i);
  joints[3].lower = lower;
  return MecanumWmm(vamm::MecanumBased(0.0759, 0.319, 0.2755), Gen3(joints, gen3.tool_offset()),
                    vamm::mount_from_xyz_yaw(0.1, 0.0, 0.3, 0.0), 15.0);
}

struct ReachOut {
  double least_joint4 = std::numeric_limits<double>::infinity();
  double largest_ee_error = 0.0;    // |p - p_ref| [m]
  double largest_base_error = 0.0;  // |x_b - x_b^d| [m]
  int most_held = 0;
};

// The EE reference moves 0.2 m outwards at 0.1 m/s (along the arm's reach at q0) while the base
// reference holds; q integrated kinematically for 3 s at dt = 1 ms.
ReachOut reach_out(MecanumWmm model, const FixedController::Config& config) {
  FixedController controller(model, config);
  Vector10 q = q0();
  const vamm::Pose<double> start = ee_pose_at(model, q);
  controller.reset(start);
  const Eigen::Vector3d direction =
      Eigen::AngleAxisd(q(2), Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  const Eigen::Vector2d x_b = q.head<2>();
  const double dt = 1e-3;
  ReachOut out;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * dt;
    vamm::Pose<double> reference = start;
    reference.position += 0.1 * std::min(t, 2.0) * direction;
    vamm::Twistd twist = vamm::Twistd::Zero();
    if (t < 2.0) twist.head<3>() = 0.1 * direction;
    REQUIRE(controller.step(q, vamm::Wrenchd::Zero(), reference, twist, x_b, Eigen::Vector2d::Zero(), dt) ==
            vamm::Status::Ok);
    REQUIRE(model.update(q) == vamm::Status::Ok);
    q += dt * model.coordinate_rates(controller.command());
    REQUIRE(model.update(q) == vamm::Status::Ok);
    out.least_joint4 = std::min(out.least_joint4, q(6));
    const double ee_error = (model.ee_pose().translation() - reference.position).norm();
    out.largest_ee_error = std::max(out.largest_ee_error, ee_error);
    out.largest_base_error = std::max(out.largest_base_error, (q.head<2>() - x_b).norm());
    out.most_held = std::max(out.most_held, controller.report().resolution.held_inputs);
  }
  return out;
}

}  // namespace

TEST_CASE("joint position limits stop a joint at its margin: the EE task slows, or the rest carry it") {
  const double stop = q0()(6) - 0.3;  // joint 4 starts 0.3 rad above its stop
  const double margin = 0.02;
  FixedController::Config off;
  const ReachOut unbounded = reach_out(wmm_with_joint4_stop(stop), off);
  REQUIRE(unbounded.least_joint4 < stop - 0.3);  // the reach takes joint 4 far past the stop
  CHECK(unbounded.largest_ee_error < 2e-4);

  FixedController::Config scaled = off;
  scaled.joint_limits.deceleration = 2.0;
  scaled.joint_limits.margin = margin;
  const ReachOut scaling = reach_out(wmm_with_joint4_stop(stop), scaled);
  // d / dt caps each cycle's step at the distance left: under exact integration the margin holds exactly.
  CHECK(scaling.least_joint4 >= stop + margin - 1e-12);
  CHECK(scaling.least_joint4 < stop + margin + 1e-3);  // and the joint gets there
  CHECK(scaling.largest_ee_error > 0.05);             // the EE task gives way
  CHECK(scaling.largest_base_error < 1e-3);
  CHECK(scaling.most_held == 0);

  FixedController::Config saturating = scaled;
  saturating.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  const ReachOut holding = reach_out(wmm_with_joint4_stop(stop), saturating);
  CHECK(holding.least_joint4 >= stop + margin - 1e-12);
  CHECK(holding.largest_ee_error < 2e-4);    // the EE task is kept, as without the stop
  CHECK(holding.largest_base_error > 0.05);  // by the base, the lower priority, giving way
  CHECK(holding.most_held >= 1);
}

TEST_CASE("far from the stops the joint position limits leave the command exactly as it is") {
  FixedController::Config config;
  config.joint_limits.deceleration = 2.0;
  config.joint_limits.margin = 0.1;
  const auto [plain, limited] = default_and_configured(config);
  CHECK(plain.norm() > 1e-3);
  CHECK((limited - plain).norm() == 0.0);
}

TEST_CASE("bad joint position limits are refused at the controller's construction, naming the field") {
  FixedController::Config config;
  config.joint_limits.deceleration = -2.0;
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: joint_limits.deceleration = -2: must be finite and >= 0");
  config.joint_limits.deceleration = 2.0;
  config.joint_limits.margin = 2.5;  // joint 2's stops are +-2.41 rad
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: joint_limits.margin = 2.5: leaves no room between a joint's stops (2 margin > "
                    "upper - lower)");
  config.joint_limits.margin = 0.1;
  config.limit_handling = static_cast<vamm::LimitHandling>(9);
  CHECK_THROWS_WITH(FixedController(mecanum_wmm(), config),
                    "vamm: limit_handling = 9: must be Scale or SaturateInNullSpace");
}
