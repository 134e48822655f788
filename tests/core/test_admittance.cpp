#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "vamm/admittance.hpp"

namespace {

using vamm::Posed;
using vamm::Twistd;
using vamm::Wrenchd;
using Vec3 = Eigen::Vector3d;

// x(t) of m x'' + b x' + k x = f from rest, underdamped: the textbook closed form.
double second_order_step(double m, double b, double k, double f, double t) {
  const double wn = std::sqrt(k / m);
  const double zeta = b / (2.0 * std::sqrt(k * m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  return f / k * (1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t)));
}

vamm::AdmittanceGains<double> gains(double m, double b, double k, double mo, double bo, double ko) {
  vamm::AdmittanceGains<double> g;
  g.translational = {Vec3::Constant(m), Vec3::Constant(b), Vec3::Constant(k)};
  g.rotational = {Vec3::Constant(mo), Vec3::Constant(bo), Vec3::Constant(ko)};
  return g;
}

}  // namespace

TEST_CASE("translational step response equals the analytic second-order solution at 1 kHz and 100 Hz") {
  // x axis of Table 2 (natural frequency 2 rad/s, damping ratio 0.5) and a stiffer, lightly damped one.
  struct Case {
    double m, b, k;
  };
  for (const Case c : {Case{400, 800, 1600}, Case{2, 3, 50}}) {
    for (const double dt : {1e-3, 1e-2}) {
      CAPTURE(c.m, c.b, c.k, dt);
      vamm::FixedAdmittance<double> adm(gains(c.m, c.b, c.k, 1, 1, 1));
      const double f = 10.0;
      Wrenchd w = Wrenchd::Zero();
      w(0) = f;
      const int steps = static_cast<int>(std::lround(10.0 / dt));
      double worst = 0.0;
      for (int i = 1; i <= steps; ++i) {
        REQUIRE(adm.step(Posed{}, Twistd::Zero(), w, dt) == vamm::Status::Ok);
        worst = std::max(
            worst, std::abs(adm.compliant_pose().position.x() - second_order_step(c.m, c.b, c.k, f, i * dt)));
      }
      // The trapezoidal rule's frequency warping is (w dt)^2 / 12: 3e-5 of f/K at 100 Hz for Table 2.
      const double wn_dt = std::sqrt(c.k / c.m) * dt;
      CHECK(worst < (f / c.k) * std::max(1e-6, 2.0 * wn_dt * wn_dt));
      CHECK(adm.compliant_pose().position.y() == 0.0);
    }
  }
}

TEST_CASE("steady state f / K0, natural frequency sqrt(K/M), damping ratio B / (2 sqrt(K M))") {
  vamm::FixedAdmittance<double> adm(vamm::paper_nominal_gains<double>());
  Wrenchd w = Wrenchd::Zero();
  w.head<3>() = Vec3(16, -8, 12);
  const double dt = 1e-3;
  double first_peak = 0.0, first_peak_time = 0.0;
  for (int i = 1; i <= 40000; ++i) {
    adm.step(Posed{}, Twistd::Zero(), w, dt);
    const double x = adm.compliant_pose().position.x();
    if (first_peak_time == 0.0 && adm.compliant_twist()(0) < 0.0) {
      first_peak = x;
      first_peak_time = i * dt;
    }
  }
  CHECK(adm.compliant_pose().position.x() == Approx(16.0 / 1600).epsilon(1e-9));
  CHECK(adm.compliant_pose().position.y() == Approx(-8.0 / 1600).epsilon(1e-9));
  CHECK(adm.compliant_pose().position.z() == Approx(12.0 / 1200).epsilon(1e-9));
  // Peak time pi / w_d and overshoot exp(-zeta pi / sqrt(1 - zeta^2)) with w_n = 2, zeta = 0.5.
  const double zeta = 800.0 / (2.0 * std::sqrt(1600.0 * 400.0));
  const double wd = 2.0 * std::sqrt(1 - zeta * zeta);
  CHECK(first_peak_time == Approx(std::acos(-1.0) / wd).margin(2e-3));
  CHECK(first_peak / 0.01 - 1.0 ==
        Approx(std::exp(-zeta * std::acos(-1.0) / std::sqrt(1 - zeta * zeta))).epsilon(1e-3));
}

TEST_CASE("the compliant frame yields along the external wrench") {
  vamm::FixedAdmittance<double> adm(vamm::paper_nominal_gains<double>());
  Wrenchd w;
  w << 5, -3, 2, 0.1, -0.2, 0.05;
  for (int i = 0; i < 3000; ++i) adm.step(Posed{}, Twistd::Zero(), w, 1e-3);
  const Vec3 p = adm.compliant_pose().position;
  CHECK(p.x() > 0);
  CHECK(p.y() < 0);
  CHECK(p.z() > 0);
  const Vec3 rotation = vamm::quat_log(adm.compliant_pose().orientation);
  CHECK(rotation.x() > 0);
  CHECK(rotation.y() < 0);
  CHECK(rotation.z() > 0);
}

TEST_CASE("a desired wrench shifts the equilibrium by -f_d / K") {
  vamm::FixedAdmittance<double> adm(vamm::paper_nominal_gains<double>());
  Wrenchd fd = Wrenchd::Zero();
  fd(1) = 4.0;
  REQUIRE(adm.set_desired_wrench(fd) == vamm::Status::Ok);
  for (int i = 0; i < 20000; ++i) adm.step(Posed{}, Twistd::Zero(), Wrenchd::Zero(), 1e-3);
  CHECK(adm.compliant_pose().position.y() == Approx(-4.0 / 1600).epsilon(1e-6));
  fd(0) = std::numeric_limits<double>::quiet_NaN();
  CHECK(adm.set_desired_wrench(fd) == vamm::Status::NonFiniteInput);
  CHECK(adm.desired_wrench()(0) == 0.0);
}

TEST_CASE("rotational small-angle response equals the linear system with the same M, B, K") {
  const double m = 3, b = 5, k = 10;
  vamm::FixedAdmittance<double> adm(gains(400, 800, 1600, m, b, k));
  const Vec3 torque(2e-4, -1e-4, 3e-4);  // angles of order 1e-5 rad
  Wrenchd w = Wrenchd::Zero();
  w.tail<3>() = torque;
  const Posed reference{Vec3(0.5, 0.1, 0.9), vamm::from_euler_xyz(-1.2, 0.4, 0.3)};
  for (const double dt : {1e-3, 1e-2}) {
    adm.reset(reference, Twistd::Zero());
    const int steps = static_cast<int>(std::lround(8.0 / dt));
    double worst = 0.0;
    for (int i = 1; i <= steps; ++i) {
      adm.step(reference, Twistd::Zero(), w, dt);
      const Vec3 angle =
          vamm::quat_log(vamm::error_quaternion(adm.compliant_pose().orientation, reference.orientation));
      for (int a = 0; a < 3; ++a)
        worst = std::max(worst, std::abs(angle(a) - second_order_step(m, b, k, torque(a), i * dt)));
    }
    const double wn_dt = std::sqrt(k / m) * dt;
    CHECK(worst < (torque.norm() / k) * std::max(1e-5, 2.0 * wn_dt * wn_dt));
  }
}

TEST_CASE("without a wrench the compliant frame follows a moving reference exactly") {
  vamm::FixedAdmittance<double> adm(vamm::paper_nominal_gains<double>());
  Posed reference;
  Twistd reference_twist;
  reference_twist << 0.1, -0.2, 0.05, 0.3, -0.1, 0.2;
  const double dt = 1e-3;
  for (int i = 0; i < 2000; ++i) {
    reference.position += dt * reference_twist.head<3>();
    reference.orientation = vamm::integrate(reference.orientation, reference_twist.tail<3>(), dt);
    REQUIRE(adm.step(reference, reference_twist, Wrenchd::Zero(), dt) == vamm::Status::Ok);
  }
  CHECK((adm.compliant_pose().position - reference.position).norm() < 1e-15);
  CHECK(vamm::orientation_error(adm.compliant_pose().orientation, reference.orientation).norm() < 1e-15);
  CHECK((adm.compliant_twist() - reference_twist).norm() < 1e-15);
}

TEST_CASE("NaN or Inf input and a bad dt give an error status, a zero twist and an untouched state") {
  vamm::VariableAdmittance<double> adm(vamm::paper_variable_parameters<double>());
  Wrenchd w;
  w << 5, 1, -2, 0.1, 0.2, 0.3;
  for (int i = 0; i < 100; ++i) adm.step(Posed{}, Twistd::Zero(), w, 1e-3);
  REQUIRE(adm.compliant_twist().norm() > 0);
  const auto error_before = adm.error();
  const auto gains_before = adm.gains();
  const Posed pose_before = adm.compliant_pose();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();

  Wrenchd bad = w;
  bad(4) = nan;
  CHECK(adm.step(Posed{}, Twistd::Zero(), bad, 1e-3) == vamm::Status::NonFiniteInput);
  CHECK(adm.compliant_twist() == Twistd::Zero());
  Posed bad_pose;
  bad_pose.position.x() = inf;
  CHECK(adm.step(bad_pose, Twistd::Zero(), w, 1e-3) == vamm::Status::NonFiniteInput);
  Twistd bad_twist = Twistd::Zero();
  bad_twist(2) = -inf;
  CHECK(adm.step(Posed{}, bad_twist, w, 1e-3) == vamm::Status::NonFiniteInput);
  Posed zero_quaternion;
  zero_quaternion.orientation.coeffs().setZero();
  CHECK(adm.step(zero_quaternion, Twistd::Zero(), w, 1e-3) == vamm::Status::NonFiniteInput);
  CHECK(adm.step(Posed{}, Twistd::Zero(), w, 0.0) == vamm::Status::InvalidTimeStep);
  CHECK(adm.step(Posed{}, Twistd::Zero(), w, -1e-3) == vamm::Status::InvalidTimeStep);
  CHECK(adm.step(Posed{}, Twistd::Zero(), w, nan) == vamm::Status::InvalidTimeStep);
  CHECK(adm.compliant_twist() == Twistd::Zero());

  CHECK(adm.error().position == error_before.position);
  CHECK(adm.error().twist == error_before.twist);
  CHECK(adm.error().orientation.coeffs() == error_before.orientation.coeffs());
  CHECK(adm.gains().translational.stiffness == gains_before.translational.stiffness);
  CHECK(adm.gains().rotational.mass == gains_before.rotational.mass);
  CHECK(adm.gain_law().alpha() == adm.gain_law().alpha());
  CHECK(adm.compliant_pose().position == pose_before.position);
  CHECK(adm.step(Posed{}, Twistd::Zero(), w, 1e-3) == vamm::Status::Ok);
}

TEST_CASE("configuration is validated at construction and names the bad field") {
  const auto message = [](auto make) -> std::string {
    try {
      make();
    } catch (const vamm::Error& e) {
      return e.what();
    }
    return "no error";
  };
  auto g = vamm::paper_nominal_gains<double>();
  g.translational.mass(1) = 0.0;
  CHECK_THAT(message([&] { vamm::FixedAdmittance<double> a(g); }), Catch::Contains("translational.mass = 0"));
  g = vamm::paper_nominal_gains<double>();
  g.rotational.stiffness(2) = -1.0;
  CHECK_THAT(message([&] { vamm::FixedAdmittance<double> a(g); }),
             Catch::Contains("rotational.stiffness = -1"));
  g = vamm::paper_nominal_gains<double>();
  g.rotational.damping(0) = 0.0;
  CHECK_THAT(message([&] { vamm::FixedAdmittance<double> a(g); }), Catch::Contains("rotational.damping"));

  auto v = vamm::paper_variable_parameters<double>();
  v.translational.xi = 0.0;
  CHECK_THAT(message([&] { vamm::VariableAdmittance<double> a(v); }),
             Catch::Contains("translational.xi = 0"));
  v = vamm::paper_variable_parameters<double>();
  v.rotational.b_min = 6.0;  // above B_O0 = 5
  CHECK_THAT(message([&] { vamm::VariableAdmittance<double> a(v); }),
             Catch::Contains("rotational.damping = 5"));
  v = vamm::paper_variable_parameters<double>();
  v.translational.b_min = 0.0;
  CHECK_THAT(message([&] { vamm::VariableAdmittance<double> a(v); }), Catch::Contains("translational.b_min"));
  v = vamm::paper_variable_parameters<double>();
  v.gamma = 1.0;
  CHECK_THAT(message([&] { vamm::VariableAdmittance<double> a(v); }), Catch::Contains("gamma = 1"));
  v = vamm::paper_variable_parameters<double>();
  v.alpha_time_constant = -0.1;
  CHECK_THAT(message([&] { vamm::VariableAdmittance<double> a(v); }), Catch::Contains("alpha_time_constant"));

  auto t = vamm::paper_tank_parameters<double>();
  t.tank.initial_energy = 2.0;
  CHECK_THAT(message([&] { vamm::EnergyTankAdmittance<double> a(t); }),
             Catch::Contains("tank.initial_energy = 2"));
  t = vamm::paper_tank_parameters<double>();
  t.tank.max_energy = t.tank.min_energy;
  CHECK_THAT(message([&] { vamm::EnergyTankAdmittance<double> a(t); }), Catch::Contains("tank.max_energy"));
  t = vamm::paper_tank_parameters<double>();
  t.variable.nominal.translational.mass(0) = -4;
  CHECK_THAT(message([&] { vamm::EnergyTankAdmittance<double> a(t); }),
             Catch::Contains("translational.mass = -4"));
  CHECK(message([] { vamm::EnergyTankAdmittance<double> a(vamm::paper_tank_parameters<double>()); }) ==
        "no error");
}

TEST_CASE("float instantiates all three laws and agrees with double") {
  vamm::FixedAdmittance<float> f(vamm::paper_nominal_gains<float>());
  vamm::VariableAdmittance<float> v(vamm::paper_variable_parameters<float>());
  vamm::EnergyTankAdmittance<float> t(vamm::paper_tank_parameters<float>());
  vamm::VariableAdmittance<double> vd(vamm::paper_variable_parameters<double>());
  vamm::Wrench<float> w;
  w << 10, 0, -5, 0.1f, 0, 0.2f;
  for (int i = 0; i < 1000; ++i) {
    REQUIRE(f.step(vamm::Pose<float>{}, vamm::Twist<float>::Zero(), w, 1e-3f) == vamm::Status::Ok);
    REQUIRE(v.step(vamm::Pose<float>{}, vamm::Twist<float>::Zero(), w, 1e-3f) == vamm::Status::Ok);
    REQUIRE(t.step(vamm::Pose<float>{}, vamm::Twist<float>::Zero(), w, 1e-3f) == vamm::Status::Ok);
    vd.step(Posed{}, Twistd::Zero(), w.cast<double>(), 1e-3);
  }
  CHECK((v.compliant_pose().position.cast<double>() - vd.compliant_pose().position).norm() < 1e-6);
  CHECK(t.gain_law().tank_energy() >= 0.0f);
  CHECK(f.monitor().storage() > 0.0f);
}
