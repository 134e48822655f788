// The kinematic rerun of Sec. 4.2 (Table 1): both scenarios through the whole controller at 1 kHz
// over 40 s, errors measured by forward kinematics of the integrated q.
#include <catch2/catch.hpp>

#include <cstdio>

#include "../../examples/dual_trajectory_rerun.hpp"

namespace {

void print(const char* name, const dual_trajectory::Metrics& m) {
  std::printf(
      "%s: EE x max %.4f rms %.4f, y max %.4f rms %.4f | base x max %.3f rms %.3f, y max %.3f rms %.3f "
      "(mm)\n",
      name, 1e3 * m.ee_x.max, 1e3 * m.ee_x.rms, 1e3 * m.ee_y.max, 1e3 * m.ee_y.rms, 1e3 * m.base_x.max,
      1e3 * m.base_x.rms, 1e3 * m.base_y.max, 1e3 * m.base_y.rms);
  std::printf("%s: peak joint speeds (rad/s)", name);
  for (int i = 0; i < 7; ++i) std::printf(" %.4f", m.peak_joint_speed(i));
  std::printf("; peak wheel %.3f; peak lambda EE %.4f base %.4f; limited %d/%d cycles\n",
              m.peak_wheel_speed.maxCoeff(), m.peak_ee_damping, m.peak_base_damping, m.limited_cycles,
              m.cycles);
}

// The Gen3's public velocity limits (joints 1-4, 5-7), independent of the model under test.
Eigen::Matrix<double, 7, 1> gen3_velocity_limits() {
  Eigen::Matrix<double, 7, 1> limits;
  limits << 1.3963, 1.3963, 1.3963, 1.3963, 1.2218, 1.2218, 1.2218;
  return limits;
}

}  // namespace

TEST_CASE("the references start on the paper's x_e0 = FK(q0)") {
  auto model = dual_trajectory::paper_model();
  REQUIRE(model.update(dual_trajectory::paper_q0()) == vamm::Status::Ok);
  const Eigen::Vector3d p = model.ee_pose().translation();
  CHECK(p.x() == Approx(0.538).margin(1e-3));
  CHECK(p.y() == Approx(-0.0246).margin(1e-3));
  CHECK(p.z() == Approx(0.895).margin(1e-3));
  // Tool z along world +x, as the paper's XYZ Euler angles [-pi/2, pi/2, -pi/2] give.
  CHECK((model.ee_pose().linear().col(2) - Eigen::Vector3d::UnitX()).norm() < 1e-2);
}

TEST_CASE("scenario 1 (R_e = R_b = 0.05 m) tracks both trajectories below Table 1's errors") {
  const dual_trajectory::Metrics m = dual_trajectory::run({0.05, 0.05});
  print("scenario 1", m);
  REQUIRE(m.status == vamm::Status::Ok);
  REQUIRE(m.cycles == 40000);
  CHECK(m.ee_x.max < 0.283e-3);
  CHECK(m.ee_x.rms < 0.0828e-3);
  CHECK(m.ee_y.max < 0.416e-3);
  CHECK(m.ee_y.rms < 0.176e-3);
  CHECK(m.base_x.max < 0.624e-3);
  CHECK(m.base_x.rms < 0.323e-3);
  CHECK(m.base_y.max < 0.643e-3);
  CHECK(m.base_y.rms < 0.305e-3);
  CHECK(m.ee_other_max < 1e-4);  // z and orientation held too
  CHECK(m.limited_cycles == 0);
  CHECK(m.peak_base_damping == 0.0);  // feasible throughout: eq. 5 reduces to the plain pseudo-inverse
  CHECK((m.peak_joint_speed.array() <= gen3_velocity_limits().array()).all());
}

TEST_CASE("scenario 2 (R_e = R_b = 0.1 m) keeps the EE within 0.7 mm while the base yields by centimetres") {
  const dual_trajectory::Metrics m = dual_trajectory::run({0.10, 0.10});
  print("scenario 2", m);
  REQUIRE(m.status == vamm::Status::Ok);
  REQUIRE(m.cycles == 40000);
  CHECK(m.ee_x.max < 0.7e-3);
  CHECK(m.ee_y.max < 0.7e-3);
  CHECK(m.ee_other_max < 1e-3);
  // The paper's base deviates by 83 mm in x and 15 mm in y; the base task is the one that yields.
  CHECK(m.base_x.max > 0.02);
  CHECK(m.base_x.max < 0.15);
  CHECK(m.base_y.max > 0.005);
  CHECK(m.peak_base_damping > 0.0);
  CHECK(m.limited_cycles > 0);
  CHECK((m.peak_joint_speed.array() <= gen3_velocity_limits().array() * (1.0 + 1e-12)).all());
}
