// The firmware's translation units (tests/firmware/controller_cycle_{float,double}.cpp, cross-built for a
// Cortex-M7), linked into this test, run on the host and under qemu on aarch64: the float cycle must agree
// with the double cycle, and a bad input must give an error status and a zero command.
#include <catch2/catch.hpp>

#include <array>
#include <limits>

#include "../firmware/controller_cycle.hpp"

namespace {

struct CycleInputs {
  std::array<double, 10> q{};
  std::array<double, 6> f_ext{};
  std::array<double, 7> ee_pose{};
  std::array<double, 6> ee_twist{};
  std::array<double, 3> base_ref{};
  std::array<double, 3> base_rate{};
};

// The arm at the paper's q0 on a base at the origin, the EE reference 1 cm ahead of the tool point
// and the operator pushing 5 N sideways: every stage of the cycle has something to do.
CycleInputs moving_inputs() {
  CycleInputs in;
  const Eigen::Matrix<double, 7, 1> arm = vamm::gen3_q0<double>();
  for (int i = 0; i < 7; ++i) in.q[std::size_t(3 + i)] = arm(i);
  vamm_firmware::Wmm<double> model(vamm::MecanumBase<double>(0.0759, 0.319, 0.2755),
                                   vamm::gen3_chain<double>(), vamm::mount_from_xyz_yaw(0.1, 0.0, 0.3, 0.0),
                                   15.0);
  REQUIRE(model.update(Eigen::Map<const Eigen::Matrix<double, 10, 1>>(in.q.data())) == vamm::Status::Ok);
  const Eigen::Vector3d p = model.ee_pose().translation();
  const Eigen::Quaterniond r(model.ee_pose().linear());
  in.ee_pose = {p.x() + 0.01, p.y(), p.z(), r.w(), r.x(), r.y(), r.z()};
  in.f_ext[1] = 5.0;
  in.base_rate[0] = 0.05;
  return in;
}

template <typename S, std::size_t N>
std::array<S, N> cast(const std::array<double, N>& a) {
  std::array<S, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = static_cast<S>(a[i]);
  return out;
}

}  // namespace

TEST_CASE("the float firmware cycle agrees with the double one") {
  REQUIRE(vamm_firmware_init_double() == 0);
  REQUIRE(vamm_firmware_init_float() == 0);
  const CycleInputs in = moving_inputs();
  const auto qf = cast<float>(in.q);
  const auto ff = cast<float>(in.f_ext);
  const auto pf = cast<float>(in.ee_pose);
  const auto tf = cast<float>(in.ee_twist);
  const auto bf = cast<float>(in.base_ref);
  const auto rf = cast<float>(in.base_rate);
  std::array<double, 11> vd{};
  std::array<float, 11> vf{};
  for (int cycle = 0; cycle < 50; ++cycle) {
    REQUIRE(vamm_firmware_cycle_double(in.q.data(), in.f_ext.data(), in.ee_pose.data(), in.ee_twist.data(),
                                       in.base_ref.data(), in.base_rate.data(), 1e-3, vd.data()) == 0);
    REQUIRE(vamm_firmware_cycle_float(qf.data(), ff.data(), pf.data(), tf.data(), bf.data(), rf.data(), 1e-3f,
                                      vf.data()) == 0);
  }
  double norm = 0.0, difference = 0.0;
  for (std::size_t i = 0; i < 11; ++i) {
    norm += vd[i] * vd[i];
    difference += (vd[i] - double(vf[i])) * (vd[i] - double(vf[i]));
  }
  REQUIRE(norm > 1e-4);  // the cycle commands a real motion
  // 50 cycles of kinematics, admittance and two damped pseudo-inverses in float (epsilon 6e-8) on a
  // configuration whose Jacobian condition number is about 10: 1e-4 relative is round-off, not slack.
  CHECK(std::sqrt(difference) <= 1e-4 * std::sqrt(norm));
}

TEST_CASE("a non-finite input to the firmware cycle returns an error status and a zero command") {
  REQUIRE(vamm_firmware_init_double() == 0);
  CycleInputs in = moving_inputs();
  in.f_ext[2] = std::numeric_limits<double>::quiet_NaN();
  std::array<double, 11> v{};
  v.fill(1.0);
  CHECK(vamm_firmware_cycle_double(in.q.data(), in.f_ext.data(), in.ee_pose.data(), in.ee_twist.data(),
                                   in.base_ref.data(), in.base_rate.data(), 1e-3,
                                   v.data()) == static_cast<int>(vamm::Status::NonFiniteInput));
  for (double value : v) CHECK(value == 0.0);
}
