#pragma once
// The kinematic rerun of Sec. 4.2 shared by examples/03_dual_trajectory_rerun.cpp and its test: the
// Gen3 on a mecanum base, references built on FK(q0), x'_e by eq. 9 with K_e = 40 I, base rows x and y
// with K_b = 20 I, eq. 6 resolved at 1 kHz and v integrated over two cycles (40 s). No wrench acts, so
// the admittance's compliant pose is the reference itself.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "vamm/base.hpp"
#include "vamm/chain.hpp"
#include "vamm/controller.hpp"
#include "vamm/gains.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace dual_trajectory {

using Model = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;
using Controller = vamm::Controller<Model, vamm::FixedGains<double>, 2>;

// A Ridgeback-class mecanum base (REFERENCE: r 0.0759 m, lx 0.319 m, ly 0.2755 m) with the arm root at
// the base origin and at its height, as the paper's x_e0 is stated. Wheels limited to 1.1 m/s rim speed.
inline Model paper_model() {
  const double wheel_radius = 0.0759;
  return Model(vamm::MecanumBase<double>(wheel_radius, 0.319, 0.2755), vamm::gen3_chain<double>(),
               Model::Transform::Identity(), 1.1 / wheel_radius);
}

// q0 of Sec. 4.1: base at the origin, arm at [0, 0, 0, 53 deg, 0, 37 deg, 0].
inline Eigen::Matrix<double, 10, 1> paper_q0() {
  Eigen::Matrix<double, 10, 1> q0;
  q0 << 0, 0, 0, vamm::gen3_q0<double>();
  return q0;
}

struct AxisErrors {
  double max = 0.0;
  double rms = 0.0;
};

struct Metrics {
  AxisErrors ee_x, ee_y, base_x, base_y;  // Table 1's columns, metres
  double ee_other_max = 0.0;              // the largest |error| of EE z (m) and |e_O| (eq. 8)
  Eigen::Matrix<double, 7, 1> peak_joint_speed = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 4, 1> peak_wheel_speed = Eigen::Matrix<double, 4, 1>::Zero();
  double peak_ee_damping = 0.0;
  double peak_base_damping = 0.0;
  int limited_cycles = 0;  // cycles in which the velocity limits scaled the command
  int cycles = 0;
  vamm::Status status = vamm::Status::Ok;
};

struct Scenario {
  double ee_radius;    // R_e of Sec. 4.2
  double base_radius;  // R_b
  double duration = 40.0;
  double dt = 1e-3;
};

inline void accumulate(AxisErrors& axis, double error) {
  axis.max = std::max(axis.max, std::abs(error));
  axis.rms += error * error;
}

inline Metrics run(const Scenario& scenario, Controller::Config config = Controller::Config{}) {
  const double w = double(EIGEN_PI) / 10.0;
  Model model = paper_model();
  Eigen::Matrix<double, 10, 1> q = paper_q0();
  model.update(q);
  const vamm::Pose<double> x_e0{model.ee_pose().translation(), Eigen::Quaterniond(model.ee_pose().linear())};
  const Eigen::Vector2d x_b0 = q.head<2>();

  Controller controller(model, config);
  controller.reset(x_e0);
  Metrics metrics;
  const int steps = int(std::lround(scenario.duration / scenario.dt));
  for (int k = 0; k < steps; ++k) {
    const double t = k * scenario.dt;
    // x_e^d(t) = x_e0 + [R_e sin(pi t/10), -R_e/2 sin(pi t/5), 0, ...]; x_b^d = x_b0 + [R_b (cos - 1), R_b
    // sin].
    const double re = scenario.ee_radius, rb = scenario.base_radius;
    vamm::Pose<double> ee_reference = x_e0;
    ee_reference.position += Eigen::Vector3d(re * std::sin(w * t), -re / 2 * std::sin(2 * w * t), 0);
    vamm::Twist<double> ee_rate = vamm::Twist<double>::Zero();
    ee_rate.head<3>() << re * w * std::cos(w * t), -re * w * std::cos(2 * w * t), 0;
    const Eigen::Vector2d base_reference = x_b0 + rb * Eigen::Vector2d(std::cos(w * t) - 1, std::sin(w * t));
    const Eigen::Vector2d base_rate = rb * w * Eigen::Vector2d(-std::sin(w * t), std::cos(w * t));

    // Errors measured here, by the forward kinematics of q, not taken from the controller's report.
    model.update(q);
    const Eigen::Vector3d ee_error = ee_reference.position - model.ee_pose().translation();
    const Eigen::Vector3d orientation_error =
        vamm::orientation_error(x_e0.orientation, Eigen::Quaterniond(model.ee_pose().linear()));
    accumulate(metrics.ee_x, ee_error.x());
    accumulate(metrics.ee_y, ee_error.y());
    accumulate(metrics.base_x, base_reference.x() - q(0));
    accumulate(metrics.base_y, base_reference.y() - q(1));
    metrics.ee_other_max = std::max({metrics.ee_other_max, std::abs(ee_error.z()), orientation_error.norm()});

    metrics.status = controller.step(q, vamm::Wrench<double>::Zero(), ee_reference, ee_rate, base_reference,
                                     base_rate, scenario.dt);
    if (!vamm::ok(metrics.status)) return metrics;
    const auto& report = controller.report();
    const auto& v = controller.command();
    metrics.peak_wheel_speed = metrics.peak_wheel_speed.cwiseMax(v.head<4>().cwiseAbs());
    metrics.peak_joint_speed = metrics.peak_joint_speed.cwiseMax(v.tail<7>().cwiseAbs());
    metrics.peak_ee_damping = std::max(metrics.peak_ee_damping, report.resolution.ee.damping);
    metrics.peak_base_damping = std::max(metrics.peak_base_damping, report.resolution.base.damping);
    metrics.limited_cycles += report.resolution.velocity_limited ? 1 : 0;
    ++metrics.cycles;

    // q' = [G(q_b) v_b; v_m], integrated over the cycle.
    q += scenario.dt * controller.model().coordinate_rates(v);
  }
  for (AxisErrors* axis : {&metrics.ee_x, &metrics.ee_y, &metrics.base_x, &metrics.base_y})
    axis->rms = std::sqrt(axis->rms / std::max(metrics.cycles, 1));
  return metrics;
}

}  // namespace dual_trajectory
