// Every Eigen assertion, including the one behind EIGEN_RUNTIME_NO_MALLOC, is counted (also in Release,
// where eigen_assert is otherwise compiled out), so a heap allocation inside solve() is caught.
#include <atomic>
namespace {
std::atomic<int> eigen_assertion_failures{0};
}
#define EIGEN_RUNTIME_NO_MALLOC
#define eigen_assert(x) ((x) ? (void)0 : (void)eigen_assertion_failures.fetch_add(1))

#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <random>

#include "vamm/redundancy.hpp"

namespace {

constexpr int kInputs = 11;  // mecanum WMM: 4 wheels + 7 arm joints
using Matrix6x11 = Eigen::Matrix<double, 6, kInputs>;
using Matrix2x11 = Eigen::Matrix<double, 2, kInputs>;
using Vector11 = Eigen::Matrix<double, kInputs, 1>;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using Resolution = vamm::PrioritizedResolution<double, kInputs>;

// The reference: Moore-Penrose pseudo-inverse by SVD (never used by the library's hot path).
Eigen::MatrixXd svd_pinv(const Eigen::MatrixXd& a) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeThinU | Eigen::ComputeThinV);
  Eigen::VectorXd inv = svd.singularValues();
  const double tol = 1e-12 * std::max(1.0, inv(0));
  for (Eigen::Index i = 0; i < inv.size(); ++i) inv(i) = inv(i) > tol ? 1.0 / inv(i) : 0.0;
  return svd.matrixV() * inv.asDiagonal() * svd.matrixU().transpose();
}

// Eq. 6 written out with SVD pseudo-inverses.
Eigen::VectorXd eq6_reference(const Eigen::MatrixXd& j, const Eigen::MatrixXd& jb, const Eigen::VectorXd& xe,
                              const Eigen::VectorXd& xb) {
  const Eigen::MatrixXd j_pinv = svd_pinv(j);
  const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(j.cols(), j.cols()) - j_pinv * j;
  return j_pinv * xe + svd_pinv(jb * n) * (xb - jb * j_pinv * xe);
}

Matrix6x11 random_jacobian(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Matrix6x11 j;
  for (Eigen::Index i = 0; i < j.size(); ++i) j(i) = u(rng);
  return j;
}

// A base-task Jacobian [G_b, 0]: only the four wheel columns are nonzero, as in eq. 3.
Matrix2x11 random_base_jacobian(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  Matrix2x11 jb = Matrix2x11::Zero();
  for (int r = 0; r < 2; ++r)
    for (int c = 0; c < 4; ++c) jb(r, c) = u(rng);
  return jb;
}

template <int Rows>
Eigen::Matrix<double, Rows, 1> random_vector(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, Rows, 1> v;
  for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = u(rng);
  return v;
}

// J = U diag(sigma) V^T with orthonormal U (6x6), V (11x6): singular values set by hand.
Matrix6x11 jacobian_with_singular_values(const Vector6& sigma) {
  static const Eigen::JacobiSVD<Eigen::MatrixXd> svd = [] {
    std::mt19937 rng(7);
    return Eigen::JacobiSVD<Eigen::MatrixXd>(random_jacobian(rng), Eigen::ComputeThinU | Eigen::ComputeThinV);
  }();
  return svd.matrixU() * sigma.asDiagonal() * svd.matrixV().transpose();
}

Resolution::Config undamped_config() {
  Resolution::Config config;
  config.ee_damping = {0.0, 0.0};
  config.base_damping = {0.0, 0.0};
  return config;
}

}  // namespace

TEST_CASE("the smallest-eigenvalue bound from the inverse is a tight lower bound") {
  std::mt19937 rng(1);
  for (int trial = 0; trial < 50; ++trial) {
    const Matrix6x11 a = random_jacobian(rng);
    Eigen::Matrix<double, 6, 6> s = a * a.transpose();
    // Spread the spectrum over several decades.
    s += std::pow(10.0, -trial % 8) * Eigen::Matrix<double, 6, 6>::Identity();
    const double exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues()(0);
    const double bound =
        vamm::detail::smallest_eigenvalue_from_inverse(Eigen::Matrix<double, 6, 6>(s.inverse()));
    CHECK(bound <= exact * (1.0 + 1e-10));
    // dls.hpp: within ((1 + sqrt(r)) / 2)^(-1/16) of lambda_min.
    CHECK(bound >= std::pow((1.0 + std::sqrt(6.0)) / 2.0, -1.0 / 16.0) * exact * (1.0 - 1e-10));
  }
  // Two or fewer rows: exact.
  const Eigen::Matrix2d s2 = (Eigen::Matrix2d() << 2.0, 0.7, 0.7, 0.5).finished();
  const double exact2 = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s2).eigenvalues()(0);
  CHECK(vamm::detail::smallest_eigenvalue_from_inverse(Eigen::Matrix2d(s2.inverse())) ==
        Approx(exact2).epsilon(1e-12));
  CHECK(vamm::detail::smallest_eigenvalue_from_inverse(Eigen::Matrix<double, 1, 1>(0.25)) == Approx(4.0));
  // Equal eigenvalues, dynamic size: the variance f/r - 1/r^2 cancels to rounding (whose size depends on
  // FMA contraction, the default on aarch64), and its square root makes that about sqrt(epsilon); the
  // bound only errs upwards on lambda_max there, towards damping early.
  const Eigen::MatrixXd identity = 3.0 * Eigen::MatrixXd::Identity(5, 5);
  const double equal = vamm::detail::smallest_eigenvalue_from_inverse(identity);
  CHECK(equal <= 1.0 / 3.0 * (1.0 + 1e-15));
  CHECK(equal == Approx(1.0 / 3.0).epsilon(1e-7));
  // The worst case for r = 6: four equal largest eigenvalues of W, two negligible ones. On P_4 = W^16
  // normalised, eigenvalues (1/4, 1/4, 1/4, 1/4, 0, 0), the bound is (4 + sqrt(40)) / 6 times 1/4.
  Eigen::Matrix<double, 6, 1> w;
  w << 1.0, 1.0, 1.0, 1.0, 1e-6, 1e-6;
  const double worst = std::pow((4.0 + std::sqrt(40.0)) / 6.0, -1.0 / 16.0);
  CHECK(vamm::detail::smallest_eigenvalue_from_inverse(Eigen::Matrix<double, 6, 6>(w.asDiagonal())) ==
        Approx(worst).epsilon(1e-9));
}

TEST_CASE("the bound stops early only where all squarings would also show no damping") {
  // Wherever lambda_min is below the threshold times the margin c^(1/16) (damping acts or nearly does)
  // the early-stopping bound must be the full smooth function, bit for bit; above it, it may stop early,
  // and then it still is a lower bound that proves lambda_min above the threshold with that margin.
  std::mt19937 rng(4);
  const double margin = std::pow((1.0 + std::sqrt(6.0)) / 2.0, 1.0 / 16.0);
  int stopped_early = 0, full_bound = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Matrix6x11 a = random_jacobian(rng);
    Eigen::Matrix<double, 6, 6> s = a * a.transpose();
    s += std::pow(10.0, -trial % 6) * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 6, 6> w = s.inverse();
    const double exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(s).eigenvalues()(0);
    // Thresholds from well below lambda_min to above it.
    const double threshold2 = exact * std::pow(10.0, 0.1 * ((trial % 13) - 9));
    const double full = vamm::detail::smallest_eigenvalue_from_inverse(w);
    const double early = vamm::detail::smallest_eigenvalue_from_inverse(w, threshold2);
    CHECK(early <= exact * (1.0 + 1e-10));
    if (exact < threshold2 * margin) {
      CHECK(early == full);
      ++full_bound;
    } else if (early != full) {
      CHECK(early >= threshold2 * margin * (1.0 - 1e-12));
      CHECK(full >= threshold2);  // the damping is zero by either
      ++stopped_early;
    }
  }
  CHECK(full_bound > 50);  // both branches are exercised
  CHECK(stopped_early > 50);
}

TEST_CASE("a two-row level's inverse and smallest eigenvalue in closed form match Eigen's") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Matrix<double, 2, 11> a;
    for (int i = 0; i < a.size(); ++i) a(i) = uniform(rng);
    // Nearly parallel rows in some trials, down to a condition number of about 1e6 of A A^T.
    a.row(1) = a.row(0) + std::pow(10.0, -(trial % 4)) * a.row(1);
    const Eigen::Matrix2d s = a * a.transpose();
    Eigen::Matrix2d inverse;
    REQUIRE(vamm::detail::invert_symmetric_2x2(s, inverse));
    const Eigen::Matrix2d reference = Eigen::FullPivLU<Eigen::Matrix2d>(s).inverse();
    CHECK((inverse - reference).norm() <= 1e-9 * reference.norm());
    CHECK((s * inverse - Eigen::Matrix2d::Identity()).norm() <= 1e-9);
    CHECK(inverse(0, 1) == inverse(1, 0));
    const double smallest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(s).eigenvalues()(0);
    CHECK(vamm::detail::smallest_eigenvalue_2x2(s) == Approx(smallest).epsilon(1e-8));
  }
  Eigen::Matrix2d inverse = Eigen::Matrix2d::Zero();
  const Eigen::Matrix2d singular = (Eigen::Matrix2d() << 1.0, 2.0, 2.0, 4.0).finished();
  const Eigen::Matrix2d indefinite = (Eigen::Matrix2d() << 1.0, 0.0, 0.0, -1.0).finished();
  const Eigen::Matrix2d not_finite = (Eigen::Matrix2d() << 1.0, 0.0, 0.0, std::nan("")).finished();
  CHECK_FALSE(vamm::detail::invert_symmetric_2x2(singular, inverse));
  CHECK_FALSE(vamm::detail::invert_symmetric_2x2(indefinite, inverse));
  CHECK_FALSE(vamm::detail::invert_symmetric_2x2(not_finite, inverse));
  CHECK(inverse.isZero());  // failure leaves the output alone
}

TEST_CASE("the EE-level null-space projector is exact away from singularities: J N = 0") {
  std::mt19937 rng(2);
  for (int trial = 0; trial < 20; ++trial) {
    const Matrix6x11 j = random_jacobian(rng);
    vamm::TaskStack<double, kInputs> stack;
    REQUIRE(stack.push(j, random_vector<6>(rng), vamm::AdaptiveDamping<double>{0.02, 0.05}) ==
            vamm::Status::Ok);
    REQUIRE(stack.report(0).damping == 0.0);
    const auto& n = stack.null_projector();
    CHECK((j * n).norm() < 1e-12);
    CHECK((n * n - n).norm() < 1e-12);          // a projector
    CHECK((n - n.transpose()).norm() < 1e-12);  // orthogonal
    CHECK(std::abs(n.trace() - 5.0) < 1e-10);   // onto the 11 - 6 = 5 dimensional null space
  }
}

TEST_CASE("with both tasks feasible both are met and the base task changes v") {
  std::mt19937 rng(3);
  Resolution resolution{Resolution::Config{}};
  for (int trial = 0; trial < 20; ++trial) {
    const Matrix6x11 j = random_jacobian(rng);
    const Matrix2x11 jb = random_base_jacobian(rng);
    const Vector6 xe = random_vector<6>(rng);
    const Eigen::Vector2d xb = 0.05 * random_vector<2>(rng);
    REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
    const Vector11& v = resolution.result().velocity;
    CHECK(resolution.result().ee.damping == 0.0);
    CHECK(resolution.result().base.damping == 0.0);
    CHECK((j * v - xe).norm() < 1e-9);
    CHECK((jb * v - xb).norm() < 1e-9);
    const Eigen::VectorXd primary_only = svd_pinv(j) * xe;
    CHECK((v - primary_only).norm() > 1e-3);
    CHECK((v - eq6_reference(j, jb, xe, xb)).norm() < 1e-9 * (1.0 + v.norm()));
  }
}

TEST_CASE("with the base task infeasible the EE task is still met exactly, the base one in least squares") {
  std::mt19937 rng(4);
  Resolution resolution{Resolution::Config{}};
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix6x11 j = random_jacobian(rng);
    Matrix2x11 jb = random_base_jacobian(rng);
    // Base row 0 becomes a combination of the EE rows: the EE task fixes it, J_b N loses rank.
    jb.row(0) = 0.03 * random_vector<6>(rng).transpose() * j;
    const Vector6 xe = random_vector<6>(rng);
    const Eigen::Vector2d xb = random_vector<2>(rng);
    REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
    const auto& result = resolution.result();
    CHECK((j * result.velocity - xe).norm() < 1e-9);
    REQUIRE(result.base.damping == Approx(resolution.config().base_damping.max_damping).epsilon(1e-6));

    // The secondary solution is the damped least-squares one: A^T (r - A mu) = lambda^2 mu (eq. 5).
    const Eigen::MatrixXd j_pinv = svd_pinv(j);
    const Eigen::MatrixXd n = Eigen::MatrixXd::Identity(kInputs, kInputs) - j_pinv * j;
    const Eigen::MatrixXd a = jb * n;
    const Eigen::VectorXd r = xb - jb * j_pinv * xe;
    const Eigen::VectorXd mu = result.velocity - j_pinv * xe;
    const double lambda2 = result.base.damping * result.base.damping;
    CHECK((a.transpose() * (r - a * mu) - lambda2 * mu).norm() < 1e-9);
    // Its residual is the least-squares minimum up to the damping, O(lambda^2 / sigma^2) on the feasible row.
    const double least_squares = (r - a * svd_pinv(a) * r).norm();
    CHECK((jb * result.velocity - xb).norm() == Approx(least_squares).epsilon(0.05));
  }
}

TEST_CASE("adaptive EE damping: exactly zero away from the singularity, DLS-bounded near it, continuous") {
  const double threshold = 0.02, max_damping = 0.05;
  Resolution::Config config;
  config.ee_damping = {threshold, max_damping};
  Resolution resolution{config};
  const Matrix2x11 jb = Matrix2x11::Zero();  // no base task: only the EE level matters here
  const Eigen::Vector2d xb = Eigen::Vector2d::Zero();
  Vector6 xe;
  xe << 0.3, -0.2, 0.1, 0.4, 0.5, -0.6;

  auto solve_at = [&](double sigma) {
    Vector6 sigmas;
    sigmas << 2.0, 1.5, 1.0, 0.7, 0.4, sigma;
    const Matrix6x11 j = jacobian_with_singular_values(sigmas);
    REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
    return std::make_pair(resolution.result(), sigmas);
  };

  for (double sigma : {1.02 * threshold, 0.05, 0.3}) {
    const auto [result, sigmas] = solve_at(sigma);
    CHECK(result.ee.damping == 0.0);
    CHECK(result.ee.sigma_min <= sigma * (1 + 1e-9));
    // Within 1.7 % of the true value, or (after the bound's early stop) at least the threshold.
    CHECK((result.ee.sigma_min >= 0.983 * sigma || result.ee.sigma_min >= threshold));
  }
  for (double sigma : {0.0, 1e-6, 0.005, 0.015, 0.019}) {
    const auto [result, sigmas] = solve_at(sigma);
    REQUIRE(result.ee.damping > 0.0);
    CHECK(result.ee.damping <= max_damping);
    const double lambda2 = result.ee.damping * result.ee.damping;
    double gain =
        0.0;  // the DLS bound: |v| <= |x| max_i sigma_i / (sigma_i^2 + lambda^2) <= |x| / (2 lambda)
    for (int i = 0; i < 6; ++i) gain = std::max(gain, sigmas(i) / (sigmas(i) * sigmas(i) + lambda2));
    CHECK(result.velocity.norm() <= xe.norm() * gain * (1.0 + 1e-9));
    CHECK(result.velocity.norm() <= xe.norm() / (2.0 * result.ee.damping) * (1.0 + 1e-9));
  }
  CHECK(solve_at(0.0).first.ee.damping == Approx(max_damping));

  // Continuity across the threshold: the largest change of v between neighbouring samples shrinks in
  // proportion to the sampling step (Lipschitz), which a jump of the damping law would not do.
  auto largest_jump = [&](double step) {
    double jump = 0.0;
    auto previous = solve_at(0.98 * threshold).first.velocity;
    for (double sigma = 0.98 * threshold + step; sigma <= 1.02 * threshold; sigma += step) {
      const Vector11 current = solve_at(sigma).first.velocity;
      jump = std::max(jump, (current - previous).norm());
      previous = current;
    }
    return jump;
  };
  const double coarse = largest_jump(1e-5 * threshold), fine = largest_jump(1e-6 * threshold);
  CHECK(fine < 0.15 * coarse);
  CHECK(fine < 1e-2 * xe.norm() / threshold);
}

namespace {

// An undamped stack of the EE level and the base level, checked against eq. 6 written out with SVD.
template <int Rows>
vamm::TaskStack<double, kInputs> undamped_two_level_stack(const Eigen::Matrix<double, Rows, kInputs>& j,
                                                          const Matrix2x11& jb,
                                                          const Eigen::Matrix<double, Rows, 1>& xe,
                                                          const Eigen::Vector2d& xb) {
  vamm::TaskStack<double, kInputs> stack;
  const vamm::AdaptiveDamping<double> none{0.0, 0.0};
  REQUIRE(stack.push(j, xe, none) == vamm::Status::Ok);
  REQUIRE(stack.push(jb, xb, none) == vamm::Status::Ok);
  CHECK((stack.velocity() - eq6_reference(j, jb, xe, xb)).norm() < 1e-9 * (1.0 + stack.velocity().norm()));
  return stack;
}

}  // namespace

TEST_CASE("the two-level stack reproduces eq. 6 and deeper levels respect every level above") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Matrix6x11 j = random_jacobian(rng);
    const Matrix2x11 jb = random_base_jacobian(rng);
    const Vector6 xe = random_vector<6>(rng);
    const Eigen::Vector2d xb = 0.05 * random_vector<2>(rng);
    vamm::TaskStack<double, kInputs> stack = undamped_two_level_stack(j, jb, xe, xb);
    const vamm::AdaptiveDamping<double> none{0.0, 0.0};

    // A third level (two joint-space rows) within the 11 - 6 - 2 = 3 remaining dimensions.
    const Eigen::Matrix<double, 2, kInputs> j3 = Eigen::Matrix<double, 2, kInputs>::Random();
    const Eigen::Vector2d x3 = random_vector<2>(rng);
    REQUIRE(stack.push(j3, x3, none) == vamm::Status::Ok);
    CHECK((j * stack.velocity() - xe).norm() < 1e-9);
    CHECK((jb * stack.velocity() - xb).norm() < 1e-9);
    CHECK((j3 * stack.velocity() - x3).norm() < 1e-9);
    // A fourth with one row (a row vector Jacobian) has 1 dimension left and is met too.
    const Eigen::Matrix<double, 1, kInputs> j4 = Eigen::Matrix<double, 1, kInputs>::Random();
    REQUIRE(stack.push(j4, Eigen::Matrix<double, 1, 1>(0.3), none) == vamm::Status::Ok);
    CHECK(std::abs((j4 * stack.velocity())(0) - 0.3) < 1e-8);
    CHECK((j * stack.velocity() - xe).norm() < 1e-9);
    CHECK((j3 * stack.velocity() - x3).norm() < 1e-8);
    CHECK(stack.null_projector().norm() < 1e-6);  // nothing left: 6 + 2 + 2 + 1 = 11
    CHECK(stack.push(j4, Eigen::Matrix<double, 1, 1>(0.0), none) == vamm::Status::InvalidConfiguration);
  }
}

TEST_CASE("a level of more than six rows is folded into the explicit projector and still gives eq. 6") {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix<double, 7, kInputs> j = Eigen::Matrix<double, 7, kInputs>::Random();
    const Matrix2x11 jb = random_base_jacobian(rng);
    const Eigen::Matrix<double, 7, 1> xe = Eigen::Matrix<double, 7, 1>::Random();
    const Eigen::Vector2d xb = 0.05 * random_vector<2>(rng);
    const vamm::TaskStack<double, kInputs> stack = undamped_two_level_stack(j, jb, xe, xb);
    CHECK(std::abs(stack.null_projector().trace() - 2.0) < 1e-9);  // 11 - 7 - 2
  }
}

namespace {

// A^T (A A^T + lambda^2 I)^-1, written out.
Eigen::MatrixXd damped_pinv(const Eigen::MatrixXd& a, double lambda) {
  const Eigen::MatrixXd gram =
      a * a.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(a.rows(), a.rows());
  return a.transpose() * gram.inverse();
}

// The priority stack with an explicit projector, P_k = N_{k-1} A_k^+ for every level (eq. 6's form), at
// the damping that the library reports for each level.
struct ExplicitStack {
  Eigen::VectorXd velocity = Eigen::VectorXd::Zero(kInputs);
  Eigen::MatrixXd projector = Eigen::MatrixXd::Identity(kInputs, kInputs);
  void push(const Eigen::MatrixXd& j, const Eigen::VectorXd& x, double lambda, bool project = true) {
    const Eigen::MatrixXd a = j * projector;
    const Eigen::MatrixXd p =
        project ? Eigen::MatrixXd(projector * damped_pinv(a, lambda)) : damped_pinv(a, lambda);
    velocity += p * (x - j * velocity);
    projector -= p * a;
  }
};

}  // namespace

TEST_CASE("N_{k-1} A_k^+ is skipped only below undamped levels, where it equals A_k^+") {
  std::mt19937 rng(17);
  const vamm::AdaptiveDamping<double> damping{0.02, 0.05};
  Vector6 sigmas;
  sigmas << 2.0, 1.5, 1.0, 0.7, 0.4, 0.004;  // below the threshold: this level is damped
  const Matrix6x11 singular = jacobian_with_singular_values(sigmas);
  const Matrix6x11 regular = random_jacobian(rng);
  const Eigen::Matrix<double, 2, kInputs> j2 = Eigen::Matrix<double, 2, kInputs>::Random();
  const Eigen::Matrix<double, 2, kInputs> j3 = Eigen::Matrix<double, 2, kInputs>::Random();
  const Vector6 x1 = random_vector<6>(rng);
  const Eigen::Vector2d x2 = random_vector<2>(rng), x3 = random_vector<2>(rng);
  for (const bool damped_on_top : {false, true}) {
    // Damped on top: the lower levels need N_{k-1}. Damped second: only the level below it needs it.
    const Matrix6x11& j1 = damped_on_top ? singular : regular;
    const Eigen::Matrix<double, 2, kInputs> j2_used =
        damped_on_top ? j2 : Eigen::Matrix<double, 2, kInputs>(1e-3 * j2);
    vamm::TaskStack<double, kInputs> stack;
    REQUIRE(stack.push(j1, x1, damping) == vamm::Status::Ok);
    REQUIRE(stack.push(j2_used, x2, damping) == vamm::Status::Ok);
    REQUIRE(stack.push(j3, x3, damping) == vamm::Status::Ok);
    const int damped_level = damped_on_top ? 0 : 1;
    REQUIRE(stack.report(damped_level).damping > 0.0);
    REQUIRE(stack.report(1 - damped_level).damping == 0.0);
    ExplicitStack reference, skipping;
    const Eigen::MatrixXd jacobians[] = {j1, j2_used, j3};
    const Eigen::VectorXd tasks[] = {x1, x2, x3};
    for (int k = 0; k < 3; ++k) {
      reference.push(jacobians[k], tasks[k], stack.report(k).damping);
      skipping.push(jacobians[k], tasks[k], stack.report(k).damping, false);
    }
    CHECK((stack.velocity() - reference.velocity).norm() <= 1e-9 * (1.0 + reference.velocity.norm()));
    CHECK((stack.null_projector() - reference.projector).norm() <= 1e-9);
    // Negative control: skipping the product below the damped level would be visibly wrong.
    CHECK((skipping.velocity - reference.velocity).norm() > 1e-6);
  }
}

TEST_CASE("a level that fails leaves the stack, its velocity and its projector as they were") {
  std::mt19937 rng(16);
  const Matrix6x11 j = random_jacobian(rng);
  const Matrix2x11 jb = random_base_jacobian(rng);
  vamm::TaskStack<double, kInputs> stack;
  const vamm::AdaptiveDamping<double> none{0.0, 0.0};
  REQUIRE(stack.push(j, random_vector<6>(rng), none) == vamm::Status::Ok);
  const Vector11 velocity = stack.velocity();
  const Eigen::Matrix<double, kInputs, kInputs> projector = stack.null_projector();
  // Finite, but its Gram matrix overflows: the level fails after its rows were projected.
  const Matrix2x11 huge = 1e200 * jb;
  CHECK(stack.push(huge, random_vector<2>(rng), none) == vamm::Status::NumericalFailure);
  CHECK(stack.levels() == 1);
  CHECK(stack.velocity() == velocity);
  CHECK(stack.null_projector() == projector);
  // The next level then goes where the failed one would have: eq. 6 with the EE level.
  const Eigen::Vector2d xb = 0.05 * random_vector<2>(rng);
  REQUIRE(stack.push(jb, xb, none) == vamm::Status::Ok);
  CHECK((jb * stack.velocity() - xb).norm() < 1e-9);
  CHECK((j * stack.velocity() - j * velocity).norm() < 1e-9);
}

TEST_CASE("velocity limits: the base task yields first and the EE direction is kept") {
  std::mt19937 rng(6);
  const Matrix6x11 j = random_jacobian(rng);
  const Matrix2x11 jb = random_base_jacobian(rng);
  const Vector6 xe = 0.05 * random_vector<6>(rng);
  const Eigen::Vector2d xb = 0.05 * random_vector<2>(rng);

  Resolution free_resolution{undamped_config()};
  REQUIRE(free_resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
  const Vector11 unlimited = free_resolution.result().velocity;
  const Vector11 primary_only = svd_pinv(j) * xe;
  REQUIRE_FALSE(free_resolution.result().velocity_limited);

  SECTION("the EE command alone fits: only the base contribution shrinks") {
    const double primary_peak = primary_only.cwiseAbs().maxCoeff();
    REQUIRE(unlimited.cwiseAbs().maxCoeff() > 1.2 * primary_peak);
    Resolution::Config config = undamped_config();
    config.velocity_limits.setConstant(1.1 * primary_peak);
    Resolution resolution{config};
    REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
    const auto& result = resolution.result();
    CHECK(result.velocity_limited);
    CHECK(result.ee.scale == 1.0);
    CHECK(result.base.scale > 0.0);
    CHECK(result.base.scale < 1.0);
    CHECK(result.velocity.cwiseAbs().maxCoeff() == Approx(1.1 * primary_peak));  // the limit is reached
    CHECK((j * result.velocity - xe).norm() < 1e-9);                             // the EE task is untouched
    CHECK((result.velocity - (primary_only + result.base.scale * (unlimited - primary_only))).norm() < 1e-9);
  }
  SECTION(
      "the EE command alone is too fast: the EE is scaled along its direction, the base keeps what room "
      "is left") {
    Vector11 limits = Vector11::Constant(10.0);
    limits(6) = 0.5 * std::abs(primary_only(6));
    Resolution::Config config = undamped_config();
    config.velocity_limits = limits;
    Resolution resolution{config};
    REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
    const auto& result = resolution.result();
    CHECK(result.ee.scale == Approx(0.5));
    CHECK((result.velocity.array().abs() <= limits.array() * (1 + 1e-12)).all());
    CHECK((j * result.velocity - result.ee.scale * xe).norm() < 1e-9);
    // v = s_1 J^+ x_e + s_2 c_2 with c_2 the base level's unscaled contribution, and s_2 the largest
    // feasible: 1, or a row at its limit that c_2 pushes outwards.
    const Vector11 base = unlimited - primary_only;
    CHECK((result.velocity - (result.ee.scale * primary_only + result.base.scale * base)).norm() < 1e-9);
    bool blocked = result.base.scale == 1.0;
    for (int i = 0; i < kInputs; ++i)
      blocked = blocked || (std::abs(std::abs(result.velocity(i)) - limits(i)) < 1e-12 * limits(i) &&
                            result.velocity(i) * base(i) > 0);
    CHECK(blocked);
  }
}

TEST_CASE("a null-space level adds N v_0, v_0 less its part in both tasks' rows, and yields first") {
  std::mt19937 rng(12);
  const Matrix6x11 j = random_jacobian(rng);
  const Matrix2x11 jb = random_base_jacobian(rng);
  const Vector6 xe = 0.05 * random_vector<6>(rng);
  const Eigen::Vector2d xb = 0.02 * random_vector<2>(rng);
  const Vector11 secondary = random_vector<kInputs>(rng);
  Resolution resolution{undamped_config()};
  REQUIRE(resolution.solve(j, jb, xe, xb) == vamm::Status::Ok);
  const Vector11 two_levels = resolution.result().velocity;
  REQUIRE(resolution.solve(j, jb, xe, xb, secondary) == vamm::Status::Ok);
  const Vector11 added = resolution.result().velocity - two_levels;

  // The reference projector onto the null space of both tasks' rows, by SVD.
  Eigen::MatrixXd tasks(8, kInputs);
  tasks << j, jb;
  const Eigen::MatrixXd projector = Eigen::MatrixXd::Identity(kInputs, kInputs) - svd_pinv(tasks) * tasks;
  CHECK((added - projector * secondary).norm() < 1e-9);
  CHECK((j * added).norm() < 1e-9);
  CHECK((jb * added).norm() < 1e-9);
  CHECK(added.norm() > 0.1 * secondary.norm());  // 3 of its 11 dimensions are left free
  CHECK(resolution.result().secondary.scale == 1.0);

  // Limits that the two tasks fit within, but not the secondary velocity: it alone is scaled.
  Resolution::Config config = undamped_config();
  config.velocity_limits.setConstant(two_levels.cwiseAbs().maxCoeff() + 0.1 * added.cwiseAbs().maxCoeff());
  Resolution limited{config};
  REQUIRE(limited.solve(j, jb, xe, xb, secondary) == vamm::Status::Ok);
  const auto& result = limited.result();
  CHECK(result.velocity_limited);
  CHECK(result.ee.scale == 1.0);
  CHECK(result.base.scale == 1.0);
  CHECK(result.secondary.scale > 0.0);
  CHECK(result.secondary.scale < 1.0);
  CHECK((result.velocity - (two_levels + result.secondary.scale * added)).norm() < 1e-9);
  CHECK((j * result.velocity - xe).norm() < 1e-9);

  // A non-finite secondary velocity is refused with a zero command; none is allocated either.
  Vector11 bad = secondary;
  bad(8) = std::numeric_limits<double>::quiet_NaN();
  CHECK(resolution.solve(j, jb, xe, xb, bad) == vamm::Status::NonFiniteInput);
  CHECK(resolution.result().velocity.isZero(0.0));
  const int before = eigen_assertion_failures.load();
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status status = resolution.solve(j, jb, xe, xb, secondary);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(status == vamm::Status::Ok);
  CHECK(eigen_assertion_failures.load() == before);
}

TEST_CASE("non-finite input gives an error status and a zero command") {
  std::mt19937 rng(8);
  Resolution resolution{Resolution::Config{}};
  Matrix6x11 j = random_jacobian(rng);
  const Matrix2x11 jb = random_base_jacobian(rng);
  Vector6 xe = random_vector<6>(rng);
  REQUIRE(resolution.solve(j, jb, xe, Eigen::Vector2d(0.01, 0.0)) == vamm::Status::Ok);
  xe(2) = std::numeric_limits<double>::quiet_NaN();
  CHECK(resolution.solve(j, jb, xe, Eigen::Vector2d(0.01, 0.0)) == vamm::Status::NonFiniteInput);
  CHECK(resolution.result().velocity.isZero(0.0));
  xe(2) = 0.0;
  j(1, 1) = std::numeric_limits<double>::infinity();
  CHECK(resolution.solve(j, jb, xe, Eigen::Vector2d(0.01, 0.0)) == vamm::Status::NonFiniteInput);
  CHECK(resolution.result().velocity.isZero(0.0));
  // Singular without damping is a numerical failure, not a silent garbage command.
  CHECK(Resolution{undamped_config()}.solve(Matrix6x11::Zero(), jb, xe, Eigen::Vector2d::Zero()) ==
        vamm::Status::NumericalFailure);
}

TEST_CASE("configuration is validated at construction, naming the field") {
  Resolution::Config config;
  config.base_damping.threshold = -0.1;
  CHECK_THROWS_WITH(Resolution{config}, "vamm: base_damping.threshold = -0.1: must be finite and >= 0");
  config = Resolution::Config{};
  config.ee_damping.max_damping = 0.0;
  CHECK_THROWS_WITH(Resolution{config}, "vamm: ee_damping.max_damping = 0: must be > 0 when threshold > 0");
  config = Resolution::Config{};
  config.velocity_limits(3) = 0.0;
  CHECK_THROWS_WITH(Resolution{config}, "vamm: velocity_limits = 0: must be > 0");
}

TEST_CASE("solve() allocates nothing for fixed sizes, for 2 and 3 base rows") {
  std::mt19937 rng(9);
  const Matrix6x11 j = random_jacobian(rng);
  const Eigen::Matrix<double, 3, kInputs> jb3 = Eigen::Matrix<double, 3, kInputs>::Random() * 0.05;
  Resolution resolution{Resolution::Config{}};
  const Vector6 xe = random_vector<6>(rng);

  const int before = eigen_assertion_failures.load();
  Eigen::internal::set_is_malloc_allowed(false);
  const vamm::Status feasible =
      resolution.solve(j, random_base_jacobian(rng), xe, Eigen::Vector2d(0.01, 0.02));
  const vamm::Status three_rows = resolution.solve(j, jb3, xe, Eigen::Vector3d(0.01, 0.02, 0.0));
  const vamm::Status singular =
      resolution.solve(j, Matrix2x11(j.topRows<2>()), xe, Eigen::Vector2d(0.01, 0.02));
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(feasible == vamm::Status::Ok);
  CHECK(three_rows == vamm::Status::Ok);
  CHECK(singular == vamm::Status::Ok);
  CHECK(eigen_assertion_failures.load() == before);

  // The detector works: a dynamic allocation under the same guard is counted.
  Eigen::internal::set_is_malloc_allowed(false);
  Eigen::VectorXd heap(16);
  Eigen::internal::set_is_malloc_allowed(true);
  CHECK(eigen_assertion_failures.load() > before);
  (void)heap;
}

TEST_CASE("float instantiates and agrees with double; dynamic sizes agree with fixed ones") {
  std::mt19937 rng(10);
  const Matrix6x11 j = random_jacobian(rng);
  const Matrix2x11 jb = random_base_jacobian(rng);
  const Vector6 xe = random_vector<6>(rng);
  const Eigen::Vector2d xb(0.02, -0.01);
  Resolution fixed{Resolution::Config{}};
  REQUIRE(fixed.solve(j, jb, xe, xb) == vamm::Status::Ok);

  vamm::PrioritizedResolution<float, kInputs> single{vamm::PrioritizedResolution<float, kInputs>::Config{}};
  REQUIRE(single.solve(j.cast<float>(), jb.cast<float>(), xe.cast<float>(), xb.cast<float>()) ==
          vamm::Status::Ok);
  CHECK((single.result().velocity.cast<double>() - fixed.result().velocity).norm() <
        1e-3 * fixed.result().velocity.norm());

  using Dynamic = vamm::PrioritizedResolution<double, Eigen::Dynamic>;
  Dynamic dynamic{Dynamic::Config(kInputs)};
  REQUIRE(dynamic.solve(Eigen::MatrixXd(j), Eigen::MatrixXd(jb), Eigen::VectorXd(xe), Eigen::VectorXd(xb)) ==
          vamm::Status::Ok);
  CHECK((dynamic.result().velocity - fixed.result().velocity).norm() < 1e-12);
}
