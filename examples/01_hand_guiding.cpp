// The 1-D hand-guiding comparison of Sec. 4.3 (Fig. 11, Table 4) without a simulator: one operator
// model, a spring-damper hand (8000 N/m, 60 N s/m) whose anchor moves 20 mm along x by a minimum-jerk
// profile over 2.5 s from 1.95 s and lets go at 5.42 s, meets the fixed, the variable and the
// energy-tank admittance in turn. Prints the peak interaction force and the operator's work of each;
// exits non-zero unless variable < energy tank < fixed on both.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "vamm/admittance.hpp"

namespace {

struct Outcome {
  double peak_force = 0.0;
  double operator_work = 0.0;
  double peak_displacement = 0.0;
};

template <typename Admittance>
Outcome hand_guiding(Admittance& adm, double dt) {
  Outcome out;
  const int steps = static_cast<int>(std::lround(10.0 / dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * dt;
    const double s = std::clamp((t - 1.95) / 2.5, 0.0, 1.0);
    const double anchor = 0.02 * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
    const double anchor_rate = (t > 1.95 && t < 4.45) ? 0.02 * 30.0 * s * s * (1 - s) * (1 - s) / 2.5 : 0.0;
    const double x = adm.compliant_pose().position.x(), v = adm.compliant_twist()(0);
    const double f = t < 5.42 ? 8000.0 * (anchor - x) + 60.0 * (anchor_rate - v) : 0.0;
    vamm::Wrenchd w = vamm::Wrenchd::Zero();
    w(0) = f;
    if (adm.step(vamm::Posed{}, vamm::Twistd::Zero(), w, dt) != vamm::Status::Ok) return Outcome{};
    out.peak_force = std::max(out.peak_force, std::abs(f));
    out.operator_work += f * 0.5 * (v + adm.compliant_twist()(0)) * dt;
    out.peak_displacement = std::max(out.peak_displacement, adm.compliant_pose().position.x());
  }
  return out;
}

}  // namespace

int main() {
  const double dt = 1e-3;
  vamm::FixedAdmittance<double> fixed(vamm::paper_nominal_gains<double>());
  vamm::EnergyTankAdmittance<double> tank(vamm::paper_tank_parameters<double>());
  vamm::VariableAdmittance<double> variable(vamm::paper_variable_parameters<double>());
  const Outcome f = hand_guiding(fixed, dt), t = hand_guiding(tank, dt), v = hand_guiding(variable, dt);
  std::printf("%-12s %14s %16s %20s\n", "law", "peak force [N]", "operator work [J]",
              "peak displacement [mm]");
  std::printf("%-12s %14.2f %16.3f %20.2f\n", "fixed", f.peak_force, f.operator_work,
              1e3 * f.peak_displacement);
  std::printf("%-12s %14.2f %16.3f %20.2f\n", "energy tank", t.peak_force, t.operator_work,
              1e3 * t.peak_displacement);
  std::printf("%-12s %14.2f %16.3f %20.2f\n", "variable", v.peak_force, v.operator_work,
              1e3 * v.peak_displacement);
  const bool ordered = v.peak_force < t.peak_force && t.peak_force < f.peak_force &&
                       v.operator_work < t.operator_work && t.operator_work < f.operator_work;
  std::printf("variable / fixed peak force: %.0f %%\n", 100.0 * v.peak_force / f.peak_force);
  return ordered ? 0 : 1;
}
