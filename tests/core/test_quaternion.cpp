#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "vamm/quaternion.hpp"

namespace {

using Quat = vamm::Quaternion<double>;
using Vec3 = vamm::Vector3<double>;
using Mat3 = Eigen::Matrix3d;

const double kPi = std::acos(-1.0);

Quat random_quaternion(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q;
}

Vec3 random_vector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Vec3(u(rng), u(rng), u(rng));
}

Mat3 rot(int axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Mat3 r = Mat3::Identity();
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  r(i, i) = c;
  r(i, j) = -s;
  r(j, i) = s;
  r(j, j) = c;
  return r;
}

}  // namespace

TEST_CASE("eq. 7 composes rotations as the matrix product R1 R2") {
  std::mt19937 rng(1);
  for (int k = 0; k < 100; ++k) {
    const Quat q1 = random_quaternion(rng), q2 = random_quaternion(rng);
    const Mat3 expected = q1.toRotationMatrix() * q2.toRotationMatrix();
    CHECK((vamm::quat_mul(q1, q2).toRotationMatrix() - expected).norm() < 1e-12);
  }
}

TEST_CASE("q (x) q^-1 is the identity, also for a non-unit quaternion") {
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    Quat q = random_quaternion(rng);
    q.coeffs() *= 3.7;
    const Quat p = vamm::quat_mul(q, vamm::quat_inverse(q));
    CHECK(std::abs(p.w() - 1.0) < 1e-12);
    CHECK(p.vec().norm() < 1e-12);
    const Quat p2 = vamm::quat_mul(vamm::quat_inverse(q), q);
    CHECK(std::abs(p2.w() - 1.0) < 1e-12);
  }
}

TEST_CASE("the product is associative") {
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Quat a = random_quaternion(rng), b = random_quaternion(rng), c = random_quaternion(rng);
    const Quat left = vamm::quat_mul(vamm::quat_mul(a, b), c);
    const Quat right = vamm::quat_mul(a, vamm::quat_mul(b, c));
    CHECK((left.coeffs() - right.coeffs()).norm() < 1e-12);
  }
}

TEST_CASE("eq. 8 equals the vector part of q_d (x) q^-1 written out") {
  std::mt19937 rng(4);
  for (int k = 0; k < 100; ++k) {
    const Quat qd = random_quaternion(rng), q = random_quaternion(rng);
    Vec3 paper = q.w() * qd.vec() - qd.w() * q.vec() - vamm::skew(qd.vec()) * q.vec();
    const double eta = qd.w() * q.w() + qd.vec().dot(q.vec());
    if (eta < 0) paper = -paper;  // the short-way representative
    CHECK((vamm::orientation_error(qd, q) - paper).norm() < 1e-12);
  }
}

TEST_CASE("the orientation error is zero exactly when the rotations agree, q against -q included") {
  std::mt19937 rng(5);
  for (int k = 0; k < 100; ++k) {
    const Quat q = random_quaternion(rng);
    Quat minus_q = q;
    minus_q.coeffs() = -q.coeffs();
    CHECK(vamm::orientation_error(q, q).norm() < 1e-15);
    CHECK(vamm::orientation_error(q, minus_q).norm() < 1e-15);
    CHECK(vamm::error_quaternion(q, minus_q).w() == Approx(1.0));
    const Quat other = vamm::quat_mul(vamm::quat_exp(random_vector(rng, 2.0)), q);
    const double angle = Eigen::AngleAxisd(other * q.inverse()).angle();
    CHECK(vamm::orientation_error(other, q).norm() == Approx(std::sin(std::min(angle, 2 * kPi - angle) / 2)));
  }
}

TEST_CASE("the error takes the short way: a rotation of more than pi comes back as less than pi") {
  const Quat q = Quat::Identity();
  const Quat qd = vamm::quat_exp(Vec3(0, 0, 1.5 * kPi));  // eta < 0 here
  REQUIRE(qd.w() < 0);
  const Vec3 e = vamm::orientation_error(qd, q);
  CHECK(e.z() == Approx(-std::sin(0.25 * kPi)));  // -pi/2 about z, the short way
}

TEST_CASE(
    "exp of small rotation vectors, below and above the series' switch, is Eigen's angle-axis quaternion") {
  std::mt19937 rng(16);
  for (int k = 0; k < 200; ++k) {
    // Angles from 1e-9 to 1e-3 rad, across the switch at 1e-4.
    const double angle = std::pow(10.0, -9.0 + 6.0 * (k / 199.0));
    const Vec3 axis = random_vector(rng, 1.0).normalized();
    const Quat q = vamm::quat_exp((angle * axis).eval());
    const Quat reference(Eigen::AngleAxisd(angle, axis));
    CHECK(std::abs(q.w() - reference.w()) <= 2e-16);
    CHECK((q.vec() - reference.vec()).norm() <= 2e-16 * angle);
  }
}

TEST_CASE("e_O is half the rotation vector to first order") {
  std::mt19937 rng(6);
  for (int k = 0; k < 50; ++k) {
    const Quat q = random_quaternion(rng);
    const Vec3 theta = random_vector(rng, 1.0).normalized() * 1e-4;
    const Quat qd = vamm::quat_mul(vamm::quat_exp(theta), q);
    CHECK((vamm::orientation_error(qd, q) - 0.5 * theta).norm() < 1e-12);
  }
}

TEST_CASE("eq. 12 is the time derivative of the quaternion under a world-axes angular velocity") {
  std::mt19937 rng(7);
  const double h = 1e-6;
  for (int k = 0; k < 50; ++k) {
    const Quat q = random_quaternion(rng);
    const Vec3 omega = random_vector(rng, 2.0);
    const Quat ahead = vamm::quat_mul(vamm::quat_exp((h * omega).eval()), q);
    const Quat behind = vamm::quat_mul(vamm::quat_exp((-h * omega).eval()), q);
    const vamm::Vector4<double> fd = (vamm::to_wxyz(ahead) - vamm::to_wxyz(behind)) / (2 * h);
    CHECK((vamm::quat_rate(q, omega) - fd).norm() < 1e-8);
  }
}

TEST_CASE("integration keeps unit norm and matches the exact rotation under constant omega") {
  std::mt19937 rng(8);
  Quat q = random_quaternion(rng);
  const Quat q0 = q;
  const Vec3 omega(0.3, -1.1, 2.0);
  const double dt = 0.01;
  for (int k = 0; k < 10000; ++k) q = vamm::integrate(q, omega, dt);
  CHECK(std::abs(q.norm() - 1.0) < 1e-14);
  const Mat3 exact =
      Eigen::AngleAxisd(omega.norm() * 100.0, omega.normalized()).toRotationMatrix() * q0.toRotationMatrix();
  CHECK((q.toRotationMatrix() - exact).norm() < 1e-9);
}

TEST_CASE("K'_O d_eps is the gradient of the potential 2 d_eps^T K_O d_eps (eq. 11)") {
  std::mt19937 rng(9);
  const double h = 1e-6;
  const Mat3 k = Eigen::Vector3d(10, 4, 7).asDiagonal();
  for (int n = 0; n < 50; ++n) {
    const Quat dq = vamm::quat_exp(random_vector(rng, 1.5));
    const auto potential = [&](const Quat& p) { return 2.0 * p.vec().dot(k * p.vec()); };
    const Vec3 torque = vamm::rotational_stiffness(dq, k) * dq.vec();
    Vec3 gradient;
    for (int i = 0; i < 3; ++i) {
      const Vec3 d = Vec3::Unit(i) * h;
      gradient(i) = (potential(vamm::quat_mul(vamm::quat_exp(d), dq)) -
                     potential(vamm::quat_mul(vamm::quat_exp((-d).eval()), dq))) /
                    (2 * h);
    }
    CHECK((torque - gradient).norm() < 1e-7);
    CHECK((vamm::quat_E(dq) - (dq.w() * Mat3::Identity() - vamm::skew(dq.vec()))).norm() == 0.0);
  }
}

TEST_CASE("for small angles K'_O d_eps is the linear spring K_O theta") {
  const Mat3 k = Eigen::Vector3d(10, 4, 7).asDiagonal();
  const Vec3 theta(1e-5, -2e-5, 3e-5);
  const Quat dq = vamm::quat_exp(theta);
  // The first neglected term is of second order, |theta|^2 |K| ~ 1e-8 here.
  CHECK((vamm::rotational_stiffness(dq, k) * dq.vec() - k * theta).norm() < 2e-8);
}

TEST_CASE("Euler XYZ is Rz(c) Ry(b) Rx(a), and the paper's tool orientation comes out") {
  std::mt19937 rng(10);
  for (int n = 0; n < 50; ++n) {
    const Vec3 e = random_vector(rng, kPi);
    const Mat3 expected = rot(2, e(2)) * rot(1, e(1)) * rot(0, e(0));
    CHECK((vamm::to_rotation_matrix(vamm::from_euler_xyz(e(0), e(1), e(2))) - expected).norm() < 1e-12);
  }
  Mat3 tool;
  tool << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  const Mat3 r = vamm::to_rotation_matrix(vamm::from_euler_xyz(-kPi / 2, kPi / 2, -kPi / 2));
  CHECK((r - tool).norm() < 1e-12);
}

TEST_CASE("rotation matrix round trip and [w, x, y, z] conversions") {
  std::mt19937 rng(11);
  for (int n = 0; n < 50; ++n) {
    const Quat q = random_quaternion(rng);
    const Quat back = vamm::from_rotation_matrix(vamm::to_rotation_matrix(q));
    CHECK(back.w() >= 0);
    CHECK(std::abs(std::abs(back.dot(q)) - 1.0) < 1e-12);
    const vamm::Vector4<double> wxyz = vamm::to_wxyz(q);
    CHECK(wxyz(0) == q.w());
    CHECK(wxyz(3) == q.z());
    CHECK(vamm::from_wxyz(wxyz).coeffs() == q.coeffs());
  }
}

TEST_CASE("log inverts exp on the short way") {
  std::mt19937 rng(12);
  for (int n = 0; n < 50; ++n) {
    const Vec3 v = random_vector(rng, 1.7);
    CHECK((vamm::quat_log(vamm::quat_exp(v)) - v).norm() < 1e-12);
  }
  CHECK(vamm::quat_log(vamm::quat_exp(Vec3(1e-9, 0, 0))).x() == Approx(1e-9));
}

TEST_CASE("float instantiates and agrees with double") {
  const vamm::Quaternion<float> a = vamm::from_euler_xyz(0.1f, -0.2f, 0.3f);
  const vamm::Quaternion<float> b = vamm::from_euler_xyz(-0.4f, 0.5f, 0.2f);
  const Quat ad = vamm::from_euler_xyz(0.1, -0.2, 0.3), bd = vamm::from_euler_xyz(-0.4, 0.5, 0.2);
  const Eigen::Vector3f e = vamm::orientation_error(a, b);
  CHECK((e.cast<double>() - vamm::orientation_error(ad, bd)).norm() < 1e-6);
  const vamm::Quaternion<float> c = vamm::integrate(a, Eigen::Vector3f(0.1f, 0.2f, 0.3f), 0.01f);
  CHECK(std::abs(c.norm() - 1.0f) < 1e-6f);
  CHECK(vamm::quat_rate(a, Eigen::Vector3f(1, 0, 0)).allFinite());
  CHECK(vamm::rotational_stiffness(a, Eigen::Matrix3f::Identity()).allFinite());
  CHECK(vamm::quat_log(a).allFinite());
  CHECK(vamm::from_rotation_matrix(vamm::to_rotation_matrix(a)).coeffs().allFinite());
}
