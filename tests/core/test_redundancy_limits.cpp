// Two properties of the prioritized resolution (eq. 5, 6) near its edges, each against a reference of
// the test's own (SVD pseudo-inverses, SVD singular values, the affine dependence of the levels on the
// task speed):
//   - the velocity limits hand over from one level to the next without a jump: sweeping the EE task
//     speed alpha across the point where the EE level alone reaches a limit, every step of the command is
//     within 3 h L, h the step in alpha and L = |a|_inf + |d c_2 / d alpha|_inf the largest slope of the
//     two levels' unscaled contributions (c_1 = alpha a, c_2 affine in alpha). The factor 3 leaves room
//     for the slope of the scales themselves (past the handover the base level's scale follows the room
//     left on the saturated row; the sweeps here reach 1.35 L). Dropping the base level to zero there, as
//     a "base yields entirely" rule does, jumps by |c_2| instead: more than 100 h L in every sweep.
//   - EE damping with threshold = lambda_max keeps the joint velocity within the damped-least-squares
//     bound on the Gen3 WMM's singular poses (elbow stretch, wrist alignment q6 = 0, shoulder alignment
//     q2 = 0): |v| <= |x'_e| / (2 lambda) where damping acts, and |v| <= |x'_e| / lambda_max everywhere on
//     the way; the default threshold (0.01, below the stretch's 0.024) lets the gain exceed that.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "vamm/base.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/redundancy.hpp"

namespace {

constexpr int kInputs = 11;
using Vector11 = Eigen::Matrix<double, kInputs, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6x11 = Eigen::Matrix<double, 6, kInputs>;
using Matrix2x11 = Eigen::Matrix<double, 2, kInputs>;
using Resolution = vamm::PrioritizedResolution<double, kInputs>;
using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;
using ArmVector = Eigen::Matrix<double, 7, 1>;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

Eigen::MatrixXd svd_pinv(const Eigen::MatrixXd& a) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::VectorXd inv = svd.singularValues();
  const double tol = 1e-12 * std::max(1.0, inv(0));
  for (Eigen::Index i = 0; i < inv.size(); ++i) inv(i) = inv(i) > tol ? 1.0 / inv(i) : 0.0;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

// Eq. 6 by SVD: the EE level's contribution J^+ x_e and the base level's N (J_b N)^+ (x_b - J_b J^+ x_e).
struct Levels {
  Vector11 ee, base;
};
Levels eq6_levels(const Matrix6x11& j, const Matrix2x11& jb, const Vector6& xe, const Eigen::Vector2d& xb) {
  const Eigen::MatrixXd j_pinv = svd_pinv(j);
  const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(kInputs, kInputs) - j_pinv * j;
  Levels levels;
  levels.ee = j_pinv * xe;
  levels.base = svd_pinv(jb * n) * (xb - jb * levels.ee);
  return levels;
}

Resolution::Config undamped_config() {
  Resolution::Config config;
  config.ee_damping = {0.0, 0.0};
  config.base_damping = {0.0, 0.0};
  return config;
}

}  // namespace

TEST_CASE("the velocity limits hand over from the EE level to the base level without a jump") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int sweeps = 0;
  for (int trial = 0; trial < 40 && sweeps < 8; ++trial) {
    Matrix6x11 j;
    for (Eigen::Index i = 0; i < j.size(); ++i) j(i) = u(rng);
    Matrix2x11 jb = Matrix2x11::Zero();
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 4; ++c) jb(r, c) = 0.2 * u(rng);
    Vector6 xe;
    for (int i = 0; i < 6; ++i) xe(i) = 0.05 * u(rng);
    const Eigen::Vector2d xb(0.05 * u(rng), 0.05 * u(rng));

    // Per unit alpha: c_1 = alpha a, c_2 = b0 + alpha b1 (eq. 6 is affine in x_e).
    const Levels at0 = eq6_levels(j, jb, 0.0 * xe, xb);
    const Levels at1 = eq6_levels(j, jb, xe, xb);
    const Vector11 a = at1.ee;
    const Vector11 b1 = at1.base - at0.base;
    // A row where the base level points back inside when the EE level reaches the limit (alpha = 1):
    // the case in which the base level still has room, so that dropping it would be a jump.
    int row = -1;
    for (int i = 0; i < kInputs; ++i)
      if (a(i) * at1.base(i) < 0 && std::abs(at1.base(i)) > 0.3 * at1.base.cwiseAbs().maxCoeff() &&
          std::abs(a(i)) > 0.2 * a.cwiseAbs().maxCoeff())
        row = i;
    if (row < 0) continue;
    ++sweeps;

    Resolution::Config config = undamped_config();
    config.velocity_limits.setConstant(100.0 * (a.cwiseAbs().maxCoeff() + at1.base.cwiseAbs().maxCoeff() +
                                               b1.cwiseAbs().maxCoeff()));
    config.velocity_limits(row) = std::abs(a(row));  // the EE level alone reaches it at alpha = 1
    Resolution resolution{config};

    const double h = 1e-5;
    const double slope = a.cwiseAbs().maxCoeff() + b1.cwiseAbs().maxCoeff();
    double largest_step = 0.0;
    Vector11 previous = Vector11::Zero();
    for (int n = 0; n <= 100000; ++n) {
      const double alpha = 0.5 + n * h;
      REQUIRE(resolution.solve(j, jb, alpha * xe, xb) == vamm::Status::Ok);
      const Vector11& v = resolution.result().velocity;
      REQUIRE((v.array().abs() <= config.velocity_limits.array() * (1 + 1e-12)).all());
      // The EE task keeps its direction: J v = s_1 alpha x_e (the base level acts in the null space).
      REQUIRE((j * v - resolution.result().ee.scale * alpha * xe).norm() < 1e-9);
      if (n > 0) largest_step = std::max(largest_step, (v - previous).cwiseAbs().maxCoeff());
      previous = v;
    }
    INFO("trial " << trial << ", row " << row << ": largest step " << largest_step << ", h L " << h * slope
                  << ", base contribution at the handover " << at1.base.cwiseAbs().maxCoeff());
    CHECK(largest_step <= 3 * h * slope);
    // What a jump would have been: the base level's whole contribution at alpha = 1.
    CHECK(at1.base.cwiseAbs().maxCoeff() > 100 * h * slope);
    // Past the handover the base level still acts: it keeps the room the EE level leaves. (Whether the
    // EE level itself must scale at 1.01 depends on how much the inward base contribution offsets it,
    // which rounding decides on some draws: only the limits and the base level's share are asserted.)
    REQUIRE(resolution.solve(j, jb, 1.01 * xe, xb) == vamm::Status::Ok);
    CHECK((resolution.result().velocity.array().abs() <= config.velocity_limits.array() * (1 + 1e-12)).all());
    CHECK(resolution.result().base.scale > 0.0);
  }
  CHECK(sweeps >= 4);
}

namespace {

Wmm make_wmm() {
  return Wmm(vamm::MecanumBase<double>(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
             vamm::mount_from_xyz_yaw<double>(0.1, 0.0, 0.3, 0.0));
}

struct SingularPose {
  const char* name;
  ArmVector regular, singular;
};

std::vector<SingularPose> singular_poses() {
  ArmVector stretch_from, stretch_to, wrist_from, wrist_to, shoulder_from, shoulder_to;
  stretch_from << 0.0, 0.7, 0.0, 60 * kDegree, 0.0, 0.5, 0.0;
  stretch_to << 0.0, 0.7, 0.0, 0.0, 0.0, 0.5, 0.0;
  wrist_from << 0, 0, 0, 53 * kDegree, 0, 37 * kDegree, 0;
  wrist_to << 0, 0, 0, 53 * kDegree, 0, 0, 0;
  shoulder_from << 0, 0.6, 0, 53 * kDegree, 0, 0, 0;
  shoulder_to << 0, 0, 0, 53 * kDegree, 0, 0, 0;
  return {{"elbow stretch q4 -> 0", stretch_from, stretch_to},
          {"wrist alignment q6 -> 0", wrist_from, wrist_to},
          {"shoulder alignment q2 -> 0", shoulder_from, shoulder_to}};
}

// |v| / |x'_e| of the single EE level along the weakest direction of J (SVD of the test's own).
struct Gain {
  double gain, damping, sigma;
};
Gain weakest_direction_gain(const Eigen::Matrix<double, 6, kInputs>& j, const vamm::AdaptiveDamping<double>& law) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(j, Eigen::ComputeThinU);
  const Vector6 xe = 0.05 * svd.matrixU().col(5);
  vamm::TaskStack<double, kInputs> stack;
  REQUIRE(stack.push(j, xe, law) == vamm::Status::Ok);
  return {stack.velocity().norm() / xe.norm(), stack.report(0).damping, svd.singularValues()(5)};
}

}  // namespace

TEST_CASE("EE damping with threshold = lambda_max keeps |v| within the DLS bound at the Gen3's singularities") {
  const double lambda_max = vamm::default_ee_damping<double>().max_damping;
  const vamm::AdaptiveDamping<double> law{lambda_max, lambda_max};
  const vamm::AdaptiveDamping<double> former = vamm::default_ee_damping<double>();
  for (const SingularPose& pose : singular_poses()) {
    INFO(pose.name);
    Wmm wmm = make_wmm();
    double former_peak = 0.0;
    for (int n = 0; n <= 50; ++n) {
      const double s = n / 50.0;
      Eigen::Matrix<double, 10, 1> q;
      q << 0.4, -0.2, 0.3, pose.regular + s * (pose.singular - pose.regular);
      REQUIRE(wmm.update(q) == vamm::Status::Ok);
      const Gain now = weakest_direction_gain(wmm.ee_jacobian(), law);
      INFO("s = " << s << ": sigma_min " << now.sigma << ", lambda " << now.damping << ", gain " << now.gain);
      CHECK(now.gain <= (1 + 1e-9) / law.max_damping);  // everywhere on the way
      if (now.damping > 0) CHECK(now.gain <= (1 + 1e-9) / (2 * now.damping));
      if (n == 50) CHECK(now.damping > 0.5 * law.max_damping);  // the singular pose is damped
      former_peak = std::max(former_peak, weakest_direction_gain(wmm.ee_jacobian(), former).gain);
    }
    // The default threshold lets the gain exceed 1 / lambda_max there (the price of an exact EE task).
    CHECK(former_peak > 1.2 / law.max_damping);
  }
  // The regular poses stay undamped and exact (the paper's q0 and a generic pose).
  Wmm wmm = make_wmm();
  ArmVector regular[2];
  regular[0] = vamm::gen3_q0<double>();
  regular[1] << 0.3, 0.5, -0.4, 1.2, 0.6, 0.8, -0.2;
  for (const ArmVector& arm : regular) {
    Eigen::Matrix<double, 10, 1> q;
    q << 0.4, -0.2, 0.3, arm;
    REQUIRE(wmm.update(q) == vamm::Status::Ok);
    CHECK(weakest_direction_gain(wmm.ee_jacobian(), law).damping == 0.0);
  }
}

// Saturation in the null space (LimitHandling::SaturateInNullSpace) and asymmetric bounds, against
// eq. 6 solved here by SVD with the held inputs' columns taken out.
namespace {

// The Gen3 WMM at q = [0, 0, 0, q0] (J, J_b) and an EE task reaching forward and up, whose eq. 6
// command moves joint 4 down.
struct Gen3Reach {
  Matrix6x11 j;
  Matrix2x11 jb;
  Vector6 xe;
};

Gen3Reach gen3_reach() {
  Wmm wmm = make_wmm();
  Eigen::Matrix<double, 10, 1> q;
  q << 0.0, 0.0, 0.0, vamm::gen3_q0<double>();
  REQUIRE(wmm.update(q) == vamm::Status::Ok);
  Gen3Reach reach{wmm.ee_jacobian(), wmm.base_task_jacobian(vamm::kBasePositionTask), Vector6::Zero()};
  reach.xe << 0.1, 0.0, 0.05, 0.0, 0.0, 0.0;
  return reach;
}

// Eq. 6 with the inputs of `held` fixed at held_velocity: the rest solve both tasks less J v_held.
Vector11 eq6_with_held(const Matrix6x11& j, const Matrix2x11& jb, const Vector6& xe,
                       const Eigen::Vector2d& xb, const Vector11& held_velocity,
                       const Eigen::Array<bool, kInputs, 1>& held) {
  Vector11 free = Vector11::Ones();
  for (int i = 0; i < kInputs; ++i)
    if (held(i)) free(i) = 0.0;
  const Levels levels = eq6_levels(j * free.asDiagonal(), jb * free.asDiagonal(), xe - j * held_velocity,
                                   xb - jb * held_velocity);
  return held_velocity + levels.ee + levels.base;
}

}  // namespace

TEST_CASE("saturation in the null space holds the inputs at their bounds and solves eq. 6 with the rest") {
  const auto [j, jb, xe] = gen3_reach();
  const Eigen::Vector2d xb(0.02, 0.0);
  Resolution::Config config = undamped_config();
  config.velocity_limits.setConstant(100.0);
  config.velocity_limits(7) = 0.05;  // joint 4
  const Levels levels = eq6_levels(j, jb, xe, xb);
  const Vector11 unlimited = levels.ee + levels.base;
  REQUIRE(unlimited(7) < -0.05);  // joint 4 wants more than its bound

  Resolution scaled{config};
  REQUIRE(scaled.solve(j, jb, xe, xb) == vamm::Status::Ok);
  CHECK(scaled.result().ee.scale < 0.2);  // scaling slows the EE task down
  CHECK(scaled.result().held_inputs == 0);

  config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  Resolution saturating{config};
  REQUIRE(saturating.solve(j, jb, xe, xb) == vamm::Status::Ok);
  const vamm::PrioritizedResult<double, kInputs>& result = saturating.result();
  const Vector11& v = result.velocity;
  CHECK(result.velocity_limited);
  CHECK(result.held_inputs == 1);
  CHECK(result.ee.scale == 1.0);
  CHECK(result.base.scale == 1.0);
  CHECK(v(7) == -0.05);  // joint 4 held at its bound
  CHECK((v.array().abs() <= config.velocity_limits.array()).all());
  CHECK((j * v - xe).norm() < 1e-9);  // the other inputs carry the whole EE task
  CHECK((jb * v - xb).norm() < 1e-9);  // and the base task
  // The rest is eq. 6 without joint 4.
  Eigen::Array<bool, kInputs, 1> held = Eigen::Array<bool, kInputs, 1>::Constant(false);
  held(7) = true;
  Vector11 held_velocity = Vector11::Zero();
  held_velocity(7) = -0.05;
  CHECK((v - eq6_with_held(j, jb, xe, xb, held_velocity, held)).norm() < 1e-9 * v.norm());

  // Within the bounds nothing is held and the command is eq. 6's.
  REQUIRE(saturating.solve(j, jb, 0.01 * xe, 0.01 * xb) == vamm::Status::Ok);
  CHECK(saturating.result().held_inputs == 0);
  CHECK_FALSE(saturating.result().velocity_limited);
  CHECK((saturating.result().velocity - 0.01 * unlimited).norm() < 1e-9 * unlimited.norm());
}

TEST_CASE("saturation in the null space hands over from the unbounded solve without a jump") {
  // Sweeping the EE task speed across the point where joint 4 reaches its bound: holding it there gives
  // the same command as the unbounded solve (its value already is the bound), so the command is
  // continuous, and past it the EE task stays exact. Each step is bounded by h times the larger of the
  // two regimes' slopes (eq. 6 per unit alpha, with and without joint 4).
  const auto [j, jb, xe] = gen3_reach();
  const Eigen::Vector2d xb(0.0, 0.0);
  const Levels per_unit = eq6_levels(j, jb, xe, xb);  // xb = 0: v is linear in alpha
  Resolution::Config config = undamped_config();
  config.velocity_limits.setConstant(100.0);
  config.velocity_limits(7) = std::abs(per_unit.ee(7) + per_unit.base(7));  // reached at alpha = 1
  config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  Resolution resolution{config};
  const double h = 1e-5;
  Eigen::Array<bool, kInputs, 1> joint4 = Eigen::Array<bool, kInputs, 1>::Constant(false);
  joint4(7) = true;
  const Vector11 held_slope = eq6_with_held(j, jb, xe, xb, Vector11::Zero(), joint4);
  const double slope =
      std::max((per_unit.ee + per_unit.base).cwiseAbs().maxCoeff(), held_slope.cwiseAbs().maxCoeff());
  double largest_step = 0.0;
  Vector11 previous = Vector11::Zero();
  int held = 0;
  for (int n = 0; n <= 20000; ++n) {
    const double alpha = 0.9 + n * h;
    REQUIRE(resolution.solve(j, jb, alpha * xe, xb) == vamm::Status::Ok);
    const Vector11& v = resolution.result().velocity;
    REQUIRE((v.array().abs() <= config.velocity_limits.array()).all());
    REQUIRE((j * v - alpha * xe).norm() < 1e-9);
    held = std::max(held, resolution.result().held_inputs);
    if (n > 0) largest_step = std::max(largest_step, (v - previous).cwiseAbs().maxCoeff());
    previous = v;
  }
  CHECK(held == 1);
  INFO("largest step " << largest_step << ", h L " << h * slope);
  CHECK(largest_step <= 3 * h * slope);
}

TEST_CASE("asymmetric bounds: a joint at its stop moves only away, scaled or held in the null space") {
  const auto [j, jb, xe] = gen3_reach();
  const Eigen::Vector2d xb(0.0, 0.0);
  REQUIRE((eq6_levels(j, jb, xe, xb).ee)(7) < 0.0);  // joint 4 would move down
  const Vector11 limits = Vector11::Constant(20.0);
  Vector11 lower = -limits, upper = limits;
  lower(7) = 0.0;  // joint 4 at its lower stop

  for (const auto handling : {vamm::LimitHandling::Scale, vamm::LimitHandling::SaturateInNullSpace}) {
    Resolution::Config config = undamped_config();
    config.velocity_limits = limits;
    config.limit_handling = handling;
    Resolution resolution{config};
    REQUIRE(resolution.set_velocity_bounds(lower, upper) == vamm::Status::Ok);
    REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
    const Vector11& v = resolution.result().velocity;
    CHECK(v(7) >= 0.0);
    CHECK(((v.array() >= lower.array()) && (v.array() <= upper.array())).all());
    if (handling == vamm::LimitHandling::Scale) {
      CHECK(resolution.result().ee.scale == 0.0);  // no room along the EE task's direction
    } else {
      CHECK(v(7) == 0.0);
      CHECK((j * v - xe).norm() < 1e-9);
    }
  }
}

TEST_CASE("velocity bounds are checked, kept within the limits, and left as they were on bad input") {
  Resolution::Config config = undamped_config();
  config.velocity_limits.setConstant(2.0);
  Resolution resolution{config};
  CHECK((resolution.lower_bounds().array() == -2.0).all());
  CHECK((resolution.upper_bounds().array() == 2.0).all());
  Vector11 lower = Vector11::Constant(-5.0), upper = Vector11::Constant(1.0);
  upper(3) = std::numeric_limits<double>::infinity();
  REQUIRE(resolution.set_velocity_bounds(lower, upper) == vamm::Status::Ok);
  CHECK((resolution.lower_bounds().array() == -2.0).all());  // intersected with -limits
  CHECK(resolution.upper_bounds()(0) == 1.0);
  CHECK(resolution.upper_bounds()(3) == 2.0);

  Vector11 nan_upper = upper;
  nan_upper(2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(resolution.set_velocity_bounds(lower, nan_upper) == vamm::Status::NonFiniteInput);
  Vector11 positive_lower = lower;
  positive_lower(5) = 0.1;  // excludes v = 0
  CHECK(resolution.set_velocity_bounds(positive_lower, upper) == vamm::Status::InvalidConfiguration);
  CHECK(resolution.upper_bounds()(0) == 1.0);
  CHECK(resolution.lower_bounds()(5) == -2.0);

  config.limit_handling = static_cast<vamm::LimitHandling>(7);
  CHECK_THROWS_WITH(Resolution{config}, "vamm: limit_handling = 7: must be Scale or SaturateInNullSpace");
}

TEST_CASE("saturation in the null space refuses a hold that would damp the EE level, and scales instead") {
  // J = [I_6, u]: holding one of inputs 0 and 1 leaves the EE level full rank (u takes its place); holding
  // both would leave it rank 5, damped.
  Eigen::Matrix<double, 6, 7> j = Eigen::Matrix<double, 6, 7>::Zero();
  j.leftCols<6>().setIdentity();
  j.col(6).setConstant(0.5 / std::sqrt(6.0));
  const Eigen::Matrix<double, 1, 7> jb = Eigen::Matrix<double, 1, 7>::Zero();
  Vector6 xe;
  xe << 0.1, -0.1, 0.0, 0.0, 0.0, 0.0;  // held at 0.02, input 0 leaves input 1 at -0.18 (u's share)
  using Resolution7 = vamm::PrioritizedResolution<double, 7>;
  Resolution7::Config config;  // the default damping
  config.velocity_limits.setConstant(std::numeric_limits<double>::infinity());
  config.velocity_limits(0) = config.velocity_limits(1) = 0.02;
  config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  Resolution7 resolution{config};
  REQUIRE(resolution.solve(j, jb, xe, Eigen::Matrix<double, 1, 1>::Zero()) == vamm::Status::Ok);
  const vamm::PrioritizedResult<double, 7>& result = resolution.result();
  CHECK(result.held_inputs == 1);
  CHECK(result.ee.damping == 0.0);
  CHECK(result.ee.scale < 1.0);
  CHECK((result.velocity.head<2>().array().abs() <= 0.02).all());
  CHECK(std::max(std::abs(result.velocity(0)), std::abs(result.velocity(1))) == 0.02);
}

// Holding an input in every level, as LimitHandling::SaturateInNullSpace does, against the per-level
// saturation of Flacco, De Luca and Khatib's multi-task SNS, where the level that takes an input past its
// bound holds it by a level of its own just above it and the levels above keep their solution. While the
// levels are undamped the two are the same command: both meet the levels above, the hold and the level
// itself in that order of priority, least-norm in what is left. The per-level reference by SVD:
// v_1 = J^+ x_e, N_1 = I - J^+ J; the hold A_h = e_i^T N_1, v_h = v_1 + A_h^+ (b - v_1,i),
// N_h = N_1 - A_h^+ A_h; then v = v_h + (J_b N_h)^+ (x_b - J_b v_h).
namespace {

Vector11 held_below_ee(const Matrix6x11& j, const Matrix2x11& jb, const Vector6& xe,
                       const Eigen::Vector2d& xb, int input, double bound) {
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(kInputs, kInputs);
  const Eigen::MatrixXd j_pinv = svd_pinv(j);
  const Eigen::MatrixXd n1 = identity - j_pinv * j;
  const Vector11 v1 = j_pinv * xe;
  const Eigen::MatrixXd hold = n1.row(input);
  const Eigen::MatrixXd hold_pinv = svd_pinv(hold);
  const Vector11 vh = v1 + hold_pinv * (bound - v1(input));
  const Eigen::MatrixXd nh = n1 - hold_pinv * hold;
  return vh + svd_pinv(jb * nh) * (xb - jb * vh);
}

}  // namespace

TEST_CASE("an input that only the base level takes past its bound is held as the per-level SNS holds it") {
  const auto [j, jb, xe] = gen3_reach();
  const Eigen::Vector2d xb(0.0, 0.0);
  const Levels levels = eq6_levels(j, jb, xe, xb);
  // Joint 4's bound between the EE level's share and the whole command's: only the base level exceeds it.
  const double ee_share = std::abs(levels.ee(7)), whole = std::abs(levels.ee(7) + levels.base(7));
  REQUIRE(ee_share < whole);
  Resolution::Config config = undamped_config();
  config.velocity_limits.setConstant(100.0);
  config.velocity_limits(7) = 0.5 * (ee_share + whole);
  config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  Resolution resolution{config};
  REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
  const vamm::PrioritizedResult<double, kInputs>& result = resolution.result();
  const Vector11& v = result.velocity;
  CHECK(result.held_inputs == 1);
  CHECK(result.ee.scale == 1.0);
  CHECK(result.base.scale == 1.0);
  CHECK(v(7) == -config.velocity_limits(7));
  CHECK((j * v - xe).norm() < 1e-9);
  CHECK((jb * v - xb).norm() < 1e-9);
  const Vector11 reference = held_below_ee(j, jb, xe, xb, 7, -config.velocity_limits(7));
  CHECK((v - reference).norm() < 1e-9 * v.norm());
}

TEST_CASE("an input that only the null-space level takes past its bound is held as per-level SNS holds it") {
  // v_0 turns joint 1 fast, which the base's free yaw lets it do within both tasks; the two tasks alone
  // leave it well within its bound. The per-level reference: eq. 6's v_2 and N_2 by SVD, the hold
  // A_h = e_1^T N_2 on top, then N_h v_0.
  const auto [j, jb, xe] = gen3_reach();
  const Eigen::Vector2d xb(0.01, -0.01);
  const Levels levels = eq6_levels(j, jb, xe, xb);
  const Vector11 two_levels = levels.ee + levels.base;
  Vector11 secondary = Vector11::Zero();
  secondary(4) = 2.0;   // joint 1
  secondary(9) = -0.5;  // joint 6
  Resolution::Config config = undamped_config();
  config.velocity_limits.setConstant(100.0);
  config.velocity_limits(4) = std::abs(two_levels(4)) + 0.05;
  config.limit_handling = vamm::LimitHandling::SaturateInNullSpace;
  Resolution resolution{config};
  REQUIRE(resolution.solve(j, jb, xe, xb, secondary) == vamm::Status::Ok);
  const vamm::PrioritizedResult<double, kInputs>& result = resolution.result();
  const Vector11& v = result.velocity;
  CHECK(result.held_inputs == 1);
  CHECK(result.secondary.scale == 1.0);
  CHECK(std::abs(v(4)) == config.velocity_limits(4));
  CHECK((j * v - xe).norm() < 1e-9);
  CHECK((jb * v - xb).norm() < 1e-9);

  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(kInputs, kInputs);
  const Eigen::Matrix<double, 8, kInputs> stacked = (Eigen::Matrix<double, 8, kInputs>() << j, jb).finished();
  const Eigen::MatrixXd stacked_pinv = svd_pinv(stacked);
  const Eigen::MatrixXd n2 = identity - stacked_pinv * stacked;
  const Vector11 free_secondary = two_levels + n2 * secondary;
  REQUIRE(std::abs(free_secondary(4)) > config.velocity_limits(4));  // v_0 alone takes it past
  const double bound = std::copysign(config.velocity_limits(4), free_secondary(4));
  const Eigen::MatrixXd hold = n2.row(4);
  const Eigen::MatrixXd hold_pinv = svd_pinv(hold);
  const Vector11 vh = two_levels + hold_pinv * (bound - two_levels(4));
  const Vector11 reference = vh + (n2 - hold_pinv * hold) * secondary;
  CHECK((v - reference).norm() < 1e-9 * v.norm());
}
