// The prioritized resolution (eq. 5, 6) and the controller on the Gen3 mecanum WMM along paths into
// singular arm poses: the elbow stretch (q4 -> 0), the wrist alignment (q6 -> 0, axes 5 and 7 collinear,
// with the shoulder's axes 1 and 3 collinear at q2 = 0), the shoulder alignment (q2 -> 0 with the wrist
// aligned) and the stretch along the vertical (q -> 0), where the base cannot help and the WMM's own J
// loses rank. Each pose is shown singular by an SVD of the test's own, and then:
//   - every level's contribution obeys the damped-least-squares bound
//       |v_k| <= |r_k| max_i sigma_i / (sigma_i^2 + lambda_k^2)  (<= |r_k| / (2 lambda_k) once damped),
//     sigma_i the singular values of that level's projected Jacobian, r_k its residual task velocity;
//   - the damping switches on where the true sigma_min crosses the threshold (the library's estimate is a
//     lower bound within 1.7 %), and the command is continuous there: across the switch point s* found by
//     bisection, |v(s* + eps) - v(s* - eps)| <= 2 eps L, L the command's largest slope along the path on
//     either side of s*, so the jump vanishes with eps. A hard switch (lambda stepping from 0 to its
//     maximum) fails that bound, which the test also shows.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <vector>

#include "vamm/base.hpp"
#include "vamm/controller.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"
#include "vamm/redundancy.hpp"

namespace {

using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;
using Resolution = vamm::PrioritizedResolution<double, Wmm::kInputs>;
using ArmVector = Eigen::Matrix<double, 7, 1>;
using Coordinates = Eigen::Matrix<double, 10, 1>;
using Inputs = Eigen::Matrix<double, 11, 1>;

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// Clearpath Ridgeback wheels and footprint (REFERENCE section 4), arm 0.3 m above the floor.
Wmm make_wmm() {
  return Wmm(vamm::MecanumBase<double>(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
             vamm::mount_from_xyz_yaw<double>(0.1, 0.0, 0.3, 0.0));
}

// A straight line in arm joint space from a regular pose (s = 0) to a singular one (s = 1).
struct SingularPath {
  const char* name;
  ArmVector regular;
  ArmVector singular;
  ArmVector at(double s) const { return regular + s * (singular - regular); }
};

std::vector<SingularPath> singular_paths() {
  ArmVector stretch_from, stretch_to, wrist_from, wrist_to, shoulder_from, shoulder_to, up_from, up_to;
  // With q3 = 0 the Gen3's small elbow offsets cancel and the stretch at q4 = 0 is exact.
  stretch_from << 0.0, 0.7, 0.0, 60 * kDegree, 0.0, 0.5, 0.0;
  stretch_to << 0.0, 0.7, 0.0, 0.0, 0.0, 0.5, 0.0;
  wrist_from << 0, 0, 0, 53 * kDegree, 0, 37 * kDegree, 0;
  wrist_to << 0, 0, 0, 53 * kDegree, 0, 0, 0;
  shoulder_from << 0, 0.6, 0, 53 * kDegree, 0, 0, 0;
  shoulder_to << 0, 0, 0, 53 * kDegree, 0, 0, 0;
  up_from << 0, 0.3, 0, 50 * kDegree, 0, 40 * kDegree, 0;
  up_to.setZero();
  return {{"elbow stretch q4 -> 0", stretch_from, stretch_to},
          {"wrist alignment q6 -> 0", wrist_from, wrist_to},
          {"shoulder alignment q2 -> 0", shoulder_from, shoulder_to},
          {"vertical stretch q -> 0", up_from, up_to}};
}

Coordinates coordinates(const ArmVector& arm) {
  Coordinates q;
  q << 0.4, -0.2, 0.3, arm;
  return q;
}

// Task velocities that ask for motion along every EE direction and a base drift.
vamm::Twistd ee_task() { return (vamm::Twistd() << 0.06, -0.04, 0.08, 0.2, -0.15, 0.1).finished(); }
Eigen::Vector2d base_task() { return {0.05, -0.03}; }

Eigen::VectorXd singular_values(const Eigen::MatrixXd& a) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(a).singularValues();
}

// max_i sigma_i / (sigma_i^2 + lambda^2): the gain of the damped pseudo-inverse (1 / sigma_min undamped).
double dls_gain(const Eigen::VectorXd& sigma, double lambda) {
  double gain = 0.0;
  for (Eigen::Index i = 0; i < sigma.size(); ++i)
    if (sigma(i) > 0.0) gain = std::max(gain, sigma(i) / (sigma(i) * sigma(i) + lambda * lambda));
  return gain;
}

// A^T (A A^T + lambda^2 I)^-1 by SVD, the reference for the library's Cholesky path.
Eigen::MatrixXd svd_damped_pinv(const Eigen::MatrixXd& a, double lambda) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::VectorXd gain = svd.singularValues();
  for (Eigen::Index i = 0; i < gain.size(); ++i) {
    const double s = gain(i);
    gain(i) = s * s + lambda * lambda > 0.0 ? s / (s * s + lambda * lambda) : 0.0;
  }
  return svd.matrixV() * gain.asDiagonal() * svd.matrixU().transpose();
}

// The two levels computed by SVD with the damping the library applied, and the bound of each level.
struct Levels {
  Eigen::VectorXd ee;    // J^+ x_e
  Eigen::VectorXd base;  // N_1 (J_b N_1)^+ (x_b - J_b J^+ x_e)
  double ee_bound = 0.0;
  double base_bound = 0.0;
  double ee_sigma_min = 0.0;
  double base_sigma_min = 0.0;
};

Levels svd_levels(const Eigen::MatrixXd& j, const Eigen::MatrixXd& jb, const Eigen::VectorXd& xe,
                  const Eigen::VectorXd& xb, double ee_lambda, double base_lambda) {
  Levels levels;
  const Eigen::MatrixXd ee_pinv = svd_damped_pinv(j, ee_lambda);
  levels.ee = ee_pinv * xe;
  const Eigen::MatrixXd n1 = Eigen::MatrixXd::Identity(j.cols(), j.cols()) - ee_pinv * j;
  const Eigen::MatrixXd projected = jb * n1;
  const Eigen::VectorXd residual = xb - jb * levels.ee;
  levels.base = n1 * (svd_damped_pinv(projected, base_lambda) * residual);
  const Eigen::VectorXd sigma_ee = singular_values(j);
  const Eigen::VectorXd sigma_base = singular_values(projected);
  levels.ee_sigma_min = sigma_ee(sigma_ee.size() - 1);
  levels.base_sigma_min = sigma_base(sigma_base.size() - 1);
  levels.ee_bound = xe.norm() * dls_gain(sigma_ee, ee_lambda);
  // |N_1| <= 1: N_1 = I - J^+ J is symmetric with eigenvalues lambda^2 / (sigma^2 + lambda^2) or 1.
  levels.base_bound = residual.norm() * dls_gain(sigma_base, base_lambda);
  return levels;
}

struct Solved {
  Inputs velocity;
  vamm::LevelReport<double> ee;
  vamm::LevelReport<double> base;
  Eigen::MatrixXd j;
  Eigen::MatrixXd jb;
};

Solved solve_at(Wmm& wmm, Resolution& resolution, const ArmVector& arm) {
  REQUIRE(wmm.update(coordinates(arm)) == vamm::Status::Ok);
  const auto jb = wmm.base_task_jacobian(vamm::kBasePositionTask);
  REQUIRE(resolution.solve(wmm.ee_jacobian(), jb, ee_task(), base_task()) == vamm::Status::Ok);
  return {resolution.result().velocity, resolution.result().ee, resolution.result().base, wmm.ee_jacobian(),
          jb};
}

// The checks of one configuration: the library's command equals the SVD reference with the damping it
// reports, that damping follows eq. 5's law at the true sigma_min, and each level obeys the DLS bound.
void check_bounds(const Solved& solved, const Resolution::Config& config) {
  const Levels ref =
      svd_levels(solved.j, solved.jb, ee_task(), base_task(), solved.ee.damping, solved.base.damping);
  const Eigen::VectorXd total = ref.ee + ref.base;
  CHECK((solved.velocity - total).norm() <= 1e-6 * (1.0 + total.norm()));
  CHECK(ref.ee.norm() <= ref.ee_bound * (1.0 + 1e-9));
  CHECK(ref.base.norm() <= ref.base_bound * (1.0 + 1e-9));
  CHECK(solved.velocity.norm() <= (ref.ee_bound + ref.base_bound) * (1.0 + 1e-6));
  if (solved.ee.damping > 0.0) CHECK(ref.ee.norm() <= ee_task().norm() / (2.0 * solved.ee.damping));
  if (solved.base.damping > 0.0) {
    const double residual = (base_task() - solved.jb * ref.ee).norm();
    CHECK(ref.base.norm() <= residual / (2.0 * solved.base.damping) * (1.0 + 1e-9));
  }
  // The reported sigma_min is a lower bound of the true one, within 1.7 % of it or else (the bound's
  // early stop, dls.hpp) at least the threshold, and lambda obeys lambda^2 = (1 - (sigma / threshold)^2)
  // lambda_max^2 below the threshold, zero above.
  const struct {
    const vamm::LevelReport<double>& report;
    double sigma;
    vamm::AdaptiveDamping<double> law;
  } levels[] = {{solved.ee, ref.ee_sigma_min, config.ee_damping},
                {solved.base, ref.base_sigma_min, config.base_damping}};
  for (const auto& level : levels) {
    CHECK(level.report.sigma_min <= level.sigma * (1.0 + 1e-9) + 1e-12);
    CHECK((level.report.sigma_min >= 0.983 * level.sigma - 1e-9 ||
           level.report.sigma_min >= level.law.threshold));
    const double s = level.report.sigma_min / level.law.threshold;
    const double expected = s < 1.0 ? level.law.max_damping * std::sqrt(1.0 - s * s) : 0.0;
    CHECK(level.report.damping == Approx(expected).margin(1e-12));
  }
}

double damping_of(const Solved& solved, bool ee_level) {
  return ee_level ? solved.ee.damping : solved.base.damping;
}

}  // namespace

TEST_CASE("each path ends in a singular pose of the Gen3 (SVD of the arm's own Jacobian)") {
  vamm::Chain<double, 7> arm = vamm::gen3_chain<double>();
  for (const SingularPath& path : singular_paths()) {
    INFO(path.name);
    REQUIRE(arm.update(path.regular) == vamm::Status::Ok);
    const Eigen::VectorXd regular = singular_values(arm.jacobian());
    REQUIRE(arm.update(path.singular) == vamm::Status::Ok);
    const Eigen::VectorXd singular = singular_values(arm.jacobian());
    CHECK(regular(5) > 0.02);
    CHECK(singular(5) < 1e-9 * singular(0));
  }
}

TEST_CASE("along every path into a singularity each level stays within its damped-least-squares bound") {
  Wmm wmm = make_wmm();
  const Resolution::Config config(11);
  Resolution resolution(config);
  double largest_ee_damping = 0.0;
  double largest_base_damping = 0.0;
  for (const SingularPath& path : singular_paths()) {
    INFO(path.name);
    for (int i = 0; i <= 200; ++i) {
      // Denser near the singular end, where the singular values fall.
      const double s = 1.0 - std::pow(1.0 - i / 200.0, 2.0);
      INFO("s = " << s);
      const Solved solved = solve_at(wmm, resolution, path.at(s));
      REQUIRE(solved.velocity.allFinite());
      check_bounds(solved, config);
      largest_ee_damping = std::max(largest_ee_damping, solved.ee.damping);
      largest_base_damping = std::max(largest_base_damping, solved.base.damping);
    }
  }
  // Both levels were damped somewhere, each up to (nearly) its maximum: the bounds were exercised.
  CHECK(largest_ee_damping > 0.9 * config.ee_damping.max_damping);
  CHECK(largest_base_damping > 0.9 * config.base_damping.max_damping);
}

TEST_CASE("the command is continuous where the damping switches on (bisection of the switch point)") {
  Wmm wmm = make_wmm();
  const Resolution::Config config(11);
  Resolution resolution(config);
  int switches = 0;
  for (const SingularPath& path : singular_paths()) {
    for (const bool ee_level : {true, false}) {
      INFO(path.name << (ee_level ? ", EE level" : ", base level"));
      auto solve = [&](double s) { return solve_at(wmm, resolution, path.at(s)); };
      // A bracket [undamped, damped] on a grid, then bisection to 1e-12 in the path parameter.
      double lo = -1.0, hi = -1.0;
      for (int i = 0; i < 1000 && hi < 0.0; ++i) {
        const double s = i / 1000.0, next = (i + 1) / 1000.0;
        if (damping_of(solve(s), ee_level) == 0.0 && damping_of(solve(next), ee_level) > 0.0) {
          lo = s;
          hi = next;
        }
      }
      if (hi < 0.0) continue;  // this level is not damped on this path
      ++switches;
      while (hi - lo > 1e-12) {
        const double mid = 0.5 * (lo + hi);
        (damping_of(solve(mid), ee_level) > 0.0 ? hi : lo) = mid;
      }
      const double s_star = 0.5 * (lo + hi);
      // The switch sits where the true sigma_min is at the threshold (the estimate errs early, by 1.7 %
      // at most).
      const Solved at_switch = solve(s_star);
      const Levels ref = svd_levels(at_switch.j, at_switch.jb, ee_task(), base_task(), 0.0, 0.0);
      const double threshold = (ee_level ? config.ee_damping : config.base_damping).threshold;
      const double sigma = ee_level ? ref.ee_sigma_min : ref.base_sigma_min;
      CHECK(sigma >= threshold * (1.0 - 1e-6));
      CHECK(sigma <= threshold / 0.983);

      // L: the largest slope of v(s) on either side of the switch, away from it.
      const double h = 1e-5;
      double slope = 0.0;
      for (int i = 1; i <= 40; ++i) {
        for (const double side : {-1.0, 1.0}) {
          const double s = s_star + side * i * 1e-3;
          if (s < 0.0 || s + h > 1.0) continue;
          slope = std::max(slope, (solve(s + h).velocity - solve(s).velocity).norm() / h);
        }
      }
      REQUIRE(slope > 0.0);
      double previous_jump = 0.0;
      for (const double eps : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
        INFO("eps = " << eps);
        const Solved before = solve(s_star - eps);
        const Solved after = solve(s_star + eps);
        REQUIRE(damping_of(before, ee_level) == 0.0);
        REQUIRE(damping_of(after, ee_level) > 0.0);
        const double jump = (after.velocity - before.velocity).norm();
        CHECK(jump <= 2.0 * eps * slope * 1.5);
        if (previous_jump > 0.0) CHECK(jump < 0.2 * previous_jump);
        previous_jump = jump;
      }
      // A hard switch at the same place, lambda from 0 straight to lambda_max, jumps by a finite amount
      // that does not shrink with eps: the bound above would refuse it.
      const double lambda_max = (ee_level ? config.ee_damping : config.base_damping).max_damping;
      const Solved before = solve(s_star - 1e-7);
      const Solved after = solve(s_star + 1e-7);
      const Levels soft = svd_levels(before.j, before.jb, ee_task(), base_task(), 0.0, 0.0);
      const Levels hard = svd_levels(after.j, after.jb, ee_task(), base_task(), ee_level ? lambda_max : 0.0,
                                     ee_level ? 0.0 : lambda_max);
      const double hard_jump = (hard.ee + hard.base - soft.ee - soft.base).norm();
      CHECK(hard_jump > 2.0 * 1e-7 * slope * 1.5 * 1e3);
    }
  }
  // The EE level switches on the vertical stretch only (elsewhere the base carries the EE), the base
  // level on the others: at least four switches were examined.
  CHECK(switches >= 4);
}

TEST_CASE("the controller driven into the vertical stretch keeps its command within the bound") {
  // A kinematic closed loop: q' = [G v_b; v_m] integrated at 1 kHz, the EE reference rising at 0.1 m/s
  // above the arm's reach, so that the loop drives the arm straight into the stretch, with the Gen3's
  // joint velocity limits and a 10 rad/s wheel limit.
  using Controller = vamm::Controller<Wmm, vamm::FixedGains<double>>;
  const Wmm wmm(vamm::MecanumBase<double>(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
                vamm::mount_from_xyz_yaw<double>(0.1, 0.0, 0.3, 0.0), 10.0);
  Controller::Config config;
  Controller controller(wmm, config);
  Wmm model = wmm;
  Coordinates q = coordinates(singular_paths()[3].at(0.6));
  REQUIRE(model.update(q) == vamm::Status::Ok);
  vamm::Posed reference{model.ee_pose().translation(), Eigen::Quaterniond(model.ee_pose().linear())};
  controller.reset(reference);
  const Eigen::Vector2d base_reference = q.head<2>();
  const double dt = 1e-3;
  vamm::Twistd rise = vamm::Twistd::Zero();
  rise(2) = 0.1;
  double largest_damping = 0.0;
  for (int k = 0; k < 3000; ++k) {
    INFO("cycle " << k);
    reference.position += rise.head<3>() * dt;
    REQUIRE(controller.step(q, vamm::Wrenchd::Zero(), reference, rise, base_reference,
                            Eigen::Vector2d::Zero(), dt) == vamm::Status::Ok);
    const Inputs v = controller.command();
    REQUIRE(v.allFinite());
    const auto& report = controller.report();
    REQUIRE(model.update(q) == vamm::Status::Ok);
    const Levels ref = svd_levels(model.ee_jacobian(), model.base_task_jacobian(vamm::kBasePositionTask),
                                  report.ee_task_velocity, report.base_task_velocity,
                                  report.resolution.ee.damping, report.resolution.base.damping);
    // The limits only scale the levels' contributions into [0, 1]: never beyond the sum of the bounds.
    CHECK(v.norm() <= (ref.ee_bound + ref.base_bound) * (1.0 + 1e-6));
    CHECK((v.array().abs() <= model.input_velocity_limits().array() * (1.0 + 1e-12)).all());
    if (report.resolution.ee.damping > 0.0)
      CHECK(ref.ee.norm() <= report.ee_task_velocity.norm() / (2.0 * report.resolution.ee.damping));
    largest_damping = std::max(largest_damping, report.resolution.ee.damping);
    q += model.coordinate_rates(v) * dt;
  }
  // The loop reached the stretch: the EE damping came in, well beyond its onset.
  CHECK(largest_damping > 0.5 * config.ee_damping.max_damping);
}
