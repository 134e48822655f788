#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "vamm/admittance.hpp"

namespace {

// The 1-D hand-guiding run of Sec. 4.3 (Fig. 9-11) without a simulator: a spring-damper hand of
// 8000 N/m and 60 N s/m whose anchor moves 20 mm along x by a minimum-jerk profile over 2.5 s from
// 1.95 s, released at 5.42 s; 10 s at 1 kHz; the reference holds the initial pose.
struct Outcome {
  double peak_force = 0.0;
  double operator_work = 0.0;  // integral of f x' dt: the work the hand does on the end effector
  double displacement_at_release = 0.0;
};

double minimum_jerk(double s) { return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s); }
double minimum_jerk_rate(double s) { return 30.0 * s * s * (1.0 - s) * (1.0 - s); }

template <typename Admittance>
Outcome hand_guiding(Admittance& adm, double dt) {
  const double k_hand = 8000.0, b_hand = 60.0, stroke = 0.02, start = 1.95, duration = 2.5, release = 5.42;
  Outcome out;
  const int steps = static_cast<int>(std::lround(10.0 / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const double s = std::clamp((t - start) / duration, 0.0, 1.0);
    const double anchor = stroke * minimum_jerk(s);
    const double anchor_rate =
        (t > start && t < start + duration) ? stroke * minimum_jerk_rate(s) / duration : 0.0;
    const double x = adm.compliant_pose().position.x(), v = adm.compliant_twist()(0);
    const double f = t < release ? k_hand * (anchor - x) + b_hand * (anchor_rate - v) : 0.0;
    vamm::Wrenchd w = vamm::Wrenchd::Zero();
    w(0) = f;
    REQUIRE(adm.step(vamm::Posed{}, vamm::Twistd::Zero(), w, dt) == vamm::Status::Ok);
    out.peak_force = std::max(out.peak_force, std::abs(f));
    out.operator_work += f * 0.5 * (v + adm.compliant_twist()(0)) * dt;
    if (t < release) out.displacement_at_release = adm.compliant_pose().position.x();
  }
  return out;
}

}  // namespace

TEST_CASE(
    "hand guiding: peak force and operator work variable < energy tank < fixed, variable <= fixed / 2") {
  for (const double dt : {1e-3, 1e-2}) {
    CAPTURE(dt);
    vamm::FixedAdmittance<double> fixed(vamm::paper_nominal_gains<double>());
    vamm::VariableAdmittance<double> variable(vamm::paper_variable_parameters<double>());
    vamm::EnergyTankAdmittance<double> tank(vamm::paper_tank_parameters<double>());
    const Outcome f = hand_guiding(fixed, dt), v = hand_guiding(variable, dt), t = hand_guiding(tank, dt);
    WARN("dt " << dt << " s: peak force [N] fixed " << f.peak_force << ", tank " << t.peak_force
               << ", variable " << v.peak_force << "; operator work [J] fixed " << f.operator_work
               << ", tank " << t.operator_work << ", variable " << v.operator_work);
    CHECK(v.peak_force < t.peak_force);
    CHECK(t.peak_force < f.peak_force);
    CHECK(v.peak_force <= 0.5 * f.peak_force);
    CHECK(v.operator_work < t.operator_work);
    CHECK(t.operator_work < f.operator_work);
    CHECK(v.operator_work <= 0.5 * f.operator_work);
    // All three follow the hand most of the 20 mm (Fig. 11b): the hand spring takes the rest.
    for (const Outcome* o : {&f, &v, &t}) {
      CHECK(o->displacement_at_release > 0.015);
      CHECK(o->displacement_at_release < 0.02);
    }
    // The fixed admittance's peak equals the static force of two springs in series at full stroke,
    // within the dynamic margin: 0.02 m * (1600 * 8000) / (1600 + 8000) = 26.7 N.
    CHECK(f.peak_force > 26.0);
    CHECK(f.peak_force < 31.0);
  }
}
