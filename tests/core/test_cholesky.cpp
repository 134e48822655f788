#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "vamm/detail/cholesky.hpp"

namespace {

template <int N>
Eigen::Matrix<double, N, N> random_spd(int seed) {
  std::srand(static_cast<unsigned>(seed));
  const Eigen::Matrix<double, N, N + 3> a = Eigen::Matrix<double, N, N + 3>::Random();
  return a * a.transpose() + 1e-3 * Eigen::Matrix<double, N, N>::Identity();
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("the factor reproduces A = L L^T and solves like Eigen's LLT", "", ((int N), N), 2, 3,
                       6) {
  for (int seed = 1; seed <= 20; ++seed) {
    const Eigen::Matrix<double, N, N> a = random_spd<N>(seed);
    const vamm::detail::Cholesky<Eigen::Matrix<double, N, N>> factor(a);
    REQUIRE(factor.ok());
    const Eigen::Matrix<double, N, N> l = factor.lower().template triangularView<Eigen::Lower>();
    CHECK((l * l.transpose() - a).norm() <= 1e-12 * a.norm());

    const Eigen::Matrix<double, N, 4> b = Eigen::Matrix<double, N, 4>::Random();
    const Eigen::Matrix<double, N, 4> x = factor.solve(b);
    const Eigen::Matrix<double, N, 4> reference = Eigen::LLT<Eigen::Matrix<double, N, N>>(a).solve(b);
    CHECK((a * x - b).norm() <= 1e-9 * b.norm() * a.norm());
    CHECK((x - reference).norm() <= 1e-9 * (1.0 + reference.norm()));
  }
}

TEST_CASE("a matrix that is not positive definite, or not finite, is refused") {
  Eigen::Matrix3d indefinite = Eigen::Matrix3d::Identity();
  indefinite(2, 2) = -1.0;
  CHECK_FALSE(vamm::detail::Cholesky<Eigen::Matrix3d>(indefinite).ok());
  CHECK_FALSE(vamm::detail::Cholesky<Eigen::Matrix3d>(Eigen::Matrix3d::Zero()).ok());
  Eigen::Matrix3d nan = Eigen::Matrix3d::Identity();
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_FALSE(vamm::detail::Cholesky<Eigen::Matrix3d>(nan).ok());
}

TEST_CASE("float factors agree with the double ones to float round-off") {
  const Eigen::Matrix<double, 6, 6> a = random_spd<6>(7);
  const vamm::detail::Cholesky<Eigen::Matrix<float, 6, 6>> f(a.cast<float>());
  const vamm::detail::Cholesky<Eigen::Matrix<double, 6, 6>> d(a);
  REQUIRE(f.ok());
  const Eigen::Matrix<double, 6, 6> lf = f.lower().cast<double>().triangularView<Eigen::Lower>();
  const Eigen::Matrix<double, 6, 6> ld = d.lower().triangularView<Eigen::Lower>();
  // 6 x 6 Cholesky: a few hundred float operations on entries of order 1; the condition number of a here
  // is below 1e4, so 1e-3 relative is float's 6e-8 epsilon times a generous growth factor.
  CHECK((lf - ld).norm() <= 1e-3 * ld.norm());
}

TEMPLATE_TEST_CASE_SIG("the inverse matches Eigen's LLT solve of the identity and is exactly symmetric", "",
                       ((int N), N), 1, 2, 3, 6) {
  using Matrix = Eigen::Matrix<double, N, N>;
  for (int seed = 1; seed <= 20; ++seed) {
    const Matrix a = random_spd<N>(seed);
    const vamm::detail::Cholesky<Matrix> factor(a);
    REQUIRE(factor.ok());
    Matrix inverse;
    factor.inverse(inverse);
    const Matrix reference = Eigen::LLT<Matrix>(a).solve(Matrix::Identity());
    CHECK((inverse - reference).norm() <= 1e-10 * reference.norm());
    CHECK((a * inverse - Matrix::Identity()).norm() <= 1e-9 * a.norm() * reference.norm());
    CHECK(inverse == inverse.transpose());
  }
}

TEST_CASE("dynamic sizes, unbounded and bounded, factor and invert like Eigen's LLT") {
  // The fixed-size kernels run with compile-time indices; dynamic sizes run the same bodies in loops.
  const Eigen::Matrix<double, 5, 5> a = random_spd<5>(11);
  const Eigen::LLT<Eigen::MatrixXd> reference(a);
  const Eigen::MatrixXd reference_inverse = reference.solve(Eigen::MatrixXd::Identity(5, 5));

  const vamm::detail::Cholesky<Eigen::MatrixXd> unbounded{Eigen::MatrixXd(a)};
  using Bounded = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;
  const vamm::detail::Cholesky<Bounded> bounded{Bounded(a)};
  REQUIRE(unbounded.ok());
  REQUIRE(bounded.ok());
  const Eigen::MatrixXd l = reference.matrixL();
  CHECK((Eigen::MatrixXd(unbounded.lower().triangularView<Eigen::Lower>()) - l).norm() <= 1e-12 * l.norm());
  CHECK((Eigen::MatrixXd(bounded.lower().triangularView<Eigen::Lower>()) - l).norm() <= 1e-12 * l.norm());

  Eigen::MatrixXd inverse(5, 5);
  unbounded.inverse(inverse);
  CHECK((inverse - reference_inverse).norm() <= 1e-10 * reference_inverse.norm());
  Bounded bounded_inverse(5, 5);
  bounded.inverse(bounded_inverse);
  CHECK((Eigen::MatrixXd(bounded_inverse) - reference_inverse).norm() <= 1e-10 * reference_inverse.norm());

  Eigen::MatrixXd indefinite = Eigen::MatrixXd::Identity(4, 4);
  indefinite(3, 3) = -1.0;
  CHECK_FALSE(vamm::detail::Cholesky<Eigen::MatrixXd>(indefinite).ok());
}
