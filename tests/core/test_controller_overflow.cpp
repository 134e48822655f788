// Finite but absurd inputs to the controller cycle: a reference twist of 1e300, a wrench, a pose, a
// configuration or a base reference whose squared norm overflows. Each is refused with
// Status::NumericalFailure and a zero command before anything changes (admittance, model, report), and
// the next good cycle continues as if the bad one never came (a clean twin run is matched bit for bit).
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>

#include "vamm/base.hpp"
#include "vamm/controller.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace {

using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;
using Coordinates = Eigen::Matrix<double, 10, 1>;
using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>>;

template <typename A, typename B>
bool same_bytes(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const typename A::PlainObject pa = a;
  const typename B::PlainObject pb = b;
  return pa.size() == pb.size() &&
         std::memcmp(pa.data(), pb.data(), sizeof(double) * std::size_t(pa.size())) == 0;
}

bool same_state(const Controller& a, const Controller& b) {
  return same_bytes(a.admittance().compliant_pose().position, b.admittance().compliant_pose().position) &&
         same_bytes(a.admittance().compliant_pose().orientation.coeffs(),
                    b.admittance().compliant_pose().orientation.coeffs()) &&
         same_bytes(a.admittance().error().position, b.admittance().error().position) &&
         same_bytes(a.admittance().error().twist, b.admittance().error().twist) &&
         same_bytes(a.model().positions(), b.model().positions()) &&
         same_bytes(a.report().ee_task_velocity, b.report().ee_task_velocity) &&
         same_bytes(a.report().resolution.velocity, b.report().resolution.velocity) &&
         same_bytes(a.report().admittance_gains.translational.stiffness,
                    b.report().admittance_gains.translational.stiffness);
}

Wmm make_wmm() {
  return Wmm(vamm::MecanumBase<double>(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
             vamm::mount_from_xyz_yaw<double>(0.1, 0.0, 0.3, 0.0), 20.0);
}

struct Cycle {
  Coordinates q;
  vamm::Wrenchd wrench;
  vamm::Posed reference;
  vamm::Twistd twist;
  Eigen::Vector2d base;
  Eigen::Vector2d base_rate;
};

Cycle good_cycle(int k, const vamm::Posed& start) {
  const double t = 1e-3 * k;
  Cycle in;
  in.q << 0.01 * t, -0.02 * t, 0.05 * t, vamm::gen3_q0<double>();
  in.wrench << 10 * std::cos(3 * t), 8 * std::sin(2 * t), -4, 0.4 * std::sin(t), 0.2, -0.3;
  in.reference = start;
  in.reference.position += Eigen::Vector3d(0.02 * t, 0.0, -0.01 * t);
  in.twist << 0.02, 0.0, -0.01, 0.0, 0.0, 0.0;
  in.base << 0.01 * t + 0.005, -0.02 * t;
  in.base_rate << 0.01, -0.02;
  return in;
}

vamm::Status step(Controller& controller, const Cycle& in) {
  return controller.step(in.q, in.wrench, in.reference, in.twist, in.base, in.base_rate, 1e-3);
}

// Every coefficient of every vector input in turn, set to `huge`.
constexpr int kCoefficients = 10 + 6 + 3 + 4 + 6 + 2 + 2;
void spoil(Cycle& in, int which, double huge) {
  int i = which;
  if (i < 10) {
    in.q(i) = huge;
  } else if ((i -= 10) < 6) {
    in.wrench(i) = huge;
  } else if ((i -= 6) < 3) {
    in.reference.position(i) = huge;
  } else if ((i -= 3) < 4) {
    in.reference.orientation.coeffs()(i) = huge;
  } else if ((i -= 4) < 6) {
    in.twist(i) = huge;
  } else if ((i -= 6) < 2) {
    in.base(i) = huge;
  } else {
    in.base_rate(i - 2) = huge;
  }
}

}  // namespace

TEST_CASE("the controller refuses a finite input whose products overflow, commands zero, changes nothing") {
  Wmm at_q0 = make_wmm();
  Coordinates q0;
  q0 << 0, 0, 0, vamm::gen3_q0<double>();
  REQUIRE(at_q0.update(q0) == vamm::Status::Ok);
  const vamm::Posed start{at_q0.ee_pose().translation(), Eigen::Quaterniond(at_q0.ee_pose().linear())};
  Controller clean(make_wmm(), Controller::Config{});
  clean.reset(start);
  Controller injected = clean;
  // 1e300 squared is far beyond the largest double (1.8e308); so is 2e154 squared (4e308).
  const double huge_values[] = {1e300, -1e300, 2e154, std::numeric_limits<double>::max()};
  int k = 0;
  for (double huge : huge_values) {
    for (int which = 0; which < kCoefficients; ++which, ++k) {
      INFO("value " << huge << ", coefficient " << which);
      const Cycle in = good_cycle(k, start);
      Cycle bad = in;
      spoil(bad, which, huge);
      const Controller before = injected;
      REQUIRE(step(injected, bad) == vamm::Status::NumericalFailure);
      REQUIRE(injected.command().isZero(0.0));
      REQUIRE(same_state(injected, before));

      REQUIRE(step(clean, in) == vamm::Status::Ok);
      REQUIRE(step(injected, in) == vamm::Status::Ok);
      REQUIRE(same_bytes(injected.command(), clean.command()));
      REQUIRE(same_state(injected, clean));
    }
  }
  CHECK(clean.command().norm() > 1e-3);  // the compared runs did move
}

TEST_CASE("large but representable inputs still run: the refusal is about overflow, not size") {
  Wmm at_q0 = make_wmm();
  Coordinates q0;
  q0 << 0, 0, 0, vamm::gen3_q0<double>();
  REQUIRE(at_q0.update(q0) == vamm::Status::Ok);
  const vamm::Posed start{at_q0.ee_pose().translation(), Eigen::Quaterniond(at_q0.ee_pose().linear())};
  Controller controller(make_wmm(), Controller::Config{});
  controller.reset(start);
  Cycle in = good_cycle(1, start);
  in.twist(0) = 1e3;  // 1 km/s: absurd for the robot, but its square is representable
  REQUIRE(step(controller, in) == vamm::Status::Ok);
  // The velocity limits hold the command within the model's bounds (wheels 20 rad/s, Gen3 joints).
  const auto& limits = controller.model().input_velocity_limits();
  CHECK((controller.command().array().abs() <= limits.array() * (1 + 1e-12)).all());
}
