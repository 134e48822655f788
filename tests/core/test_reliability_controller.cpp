// Bad input into the hot path of the controller cycle, the joint-torque wrench estimator and the door
// sequencer: NaN or Inf in every component of every input, and dt <= 0, NaN or Inf. Each is refused
// with an error status and a zero command (the estimator keeps its last estimate instead: it commands
// nothing, and a wrench that jumped to zero would itself push the admittance), the state is left as it
// was, and a twin run that sees one bad input before every good one ends bit for bit where the clean
// run ends. Finite inputs whose products overflow are refused the same way.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>

#include "vamm/base.hpp"
#include "vamm/controller.hpp"
#include "vamm/door_sequencer.hpp"
#include "vamm/estimation.hpp"
#include "vamm/gen3.hpp"
#include "vamm/mobile_manipulator.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

double bad_value(int which) { return which % 3 == 0 ? kNaN : (which % 3 == 1 ? kInf : -kInf); }

template <typename A, typename B>
bool same_bytes(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b) {
  const typename A::PlainObject pa = a;
  const typename B::PlainObject pb = b;
  return pa.size() == pb.size() &&
         std::memcmp(pa.data(), pb.data(), sizeof(double) * std::size_t(pa.size())) == 0;
}

bool same_pose(const vamm::Posed& a, const vamm::Posed& b) {
  return same_bytes(a.position, b.position) && same_bytes(a.orientation.coeffs(), b.orientation.coeffs());
}

using Wmm = vamm::MobileManipulator<vamm::MecanumBase<double>, vamm::Chain<double, 7>>;
using Coordinates = Eigen::Matrix<double, 10, 1>;

Wmm make_wmm() {
  return Wmm(vamm::MecanumBase<double>(0.0759, 0.319, 0.2755), vamm::gen3_chain<double>(),
             vamm::mount_from_xyz_yaw<double>(0.1, 0.0, 0.3, 0.0), 20.0);
}

// The EE pose at the paper's q0 with the base at the origin: the references the cycles move from.
vamm::Posed ee_pose_at_q0() {
  Wmm at_q0 = make_wmm();
  Coordinates q0;
  q0 << 0, 0, 0, vamm::gen3_q0<double>();
  REQUIRE(at_q0.update(q0) == vamm::Status::Ok);
  return {at_q0.ee_pose().translation(), Eigen::Quaterniond(at_q0.ee_pose().linear())};
}

struct CycleInputs {
  Coordinates q;
  vamm::Wrenchd wrench;
  vamm::Posed reference;
  vamm::Twistd twist;
  Eigen::Vector2d base;
  Eigen::Vector2d base_rate;
  double dt = 1e-3;
};

// A moving, nontrivial cycle k: the robot drifting, a rotating push, the references moving.
CycleInputs good_cycle(int k, const vamm::Posed& start) {
  const double t = 1e-3 * k;
  CycleInputs in;
  in.q << 0.01 * t, -0.02 * t, 0.05 * t, vamm::gen3_q0<double>();
  in.q.tail<7>() += 0.05 * Eigen::Matrix<double, 7, 1>::Constant(std::sin(t));
  in.wrench << 10 * std::cos(3 * t), 8 * std::sin(2 * t), -4, 0.4 * std::sin(t), 0.2, -0.3 * std::cos(5 * t);
  in.reference = start;
  in.reference.position += Eigen::Vector3d(0.02 * t, 0.0, -0.01 * t);
  in.twist << 0.02, 0.0, -0.01, 0.0, 0.0, 0.0;
  in.base << 0.01 * t + 0.005, -0.02 * t;
  in.base_rate << 0.01, -0.02;
  return in;
}

// Every coefficient of the cycle's vector inputs: q, the wrench, the reference position and quaternion,
// the twist, the base reference and its rate.
constexpr int kCoefficients = 10 + 6 + 3 + 4 + 6 + 2 + 2;

void set_coefficient(CycleInputs& in, int which, double value) {
  int i = which;
  if (i < 10) {
    in.q(i) = value;
  } else if ((i -= 10) < 6) {
    in.wrench(i) = value;
  } else if ((i -= 6) < 3) {
    in.reference.position(i) = value;
  } else if ((i -= 3) < 4) {
    in.reference.orientation.coeffs()(i) = value;
  } else if ((i -= 4) < 6) {
    in.twist(i) = value;
  } else if ((i -= 6) < 2) {
    in.base(i) = value;
  } else {
    in.base_rate(i - 2) = value;
  }
}

constexpr int kCycleSpoilings = kCoefficients + 5;

// The k-th way of spoiling a cycle's inputs (a non-finite coefficient, then five bad dt), and the status
// it must give.
vamm::Status spoil(CycleInputs& in, int which) {
  if (which < kCoefficients) {
    set_coefficient(in, which, bad_value(which));
    return vamm::Status::NonFiniteInput;
  }
  const double steps[] = {0.0, -1e-3, kNaN, kInf, -kInf};
  in.dt = steps[which - kCoefficients];
  return vamm::Status::InvalidTimeStep;
}

template <typename C>
vamm::Status step(C& controller, const CycleInputs& in) {
  return controller.step(in.q, in.wrench, in.reference, in.twist, in.base, in.base_rate, in.dt);
}

template <typename C>
bool same_controller_state(const C& a, const C& b) {
  return same_pose(a.admittance().compliant_pose(), b.admittance().compliant_pose()) &&
         same_bytes(a.admittance().compliant_twist(), b.admittance().compliant_twist()) &&
         same_bytes(a.admittance().error().position, b.admittance().error().position) &&
         same_bytes(a.admittance().error().twist, b.admittance().error().twist) &&
         same_bytes(a.model().positions(), b.model().positions()) &&
         same_bytes(a.model().ee_jacobian(), b.model().ee_jacobian()) &&
         same_bytes(a.report().ee_task_velocity, b.report().ee_task_velocity) &&
         same_bytes(a.report().resolution.velocity, b.report().resolution.velocity) &&
         same_bytes(a.report().admittance_gains.translational.stiffness,
                    b.report().admittance_gains.translational.stiffness);
}

}  // namespace

TEMPLATE_TEST_CASE("the controller refuses every non-finite input and bad dt and leaves no trace", "",
                   vamm::FixedGains<double>, vamm::VariableGains<double>, vamm::EnergyTankGains<double>) {
  using Controller = vamm::Controller<Wmm, TestType>;
  const Wmm wmm = make_wmm();
  Controller clean(wmm, typename Controller::Config{});
  const vamm::Posed start = ee_pose_at_q0();
  clean.reset(start);
  Controller injected = clean;
  for (int k = 0; k < 3 * kCycleSpoilings; ++k) {
    INFO("cycle " << k << ", spoiling " << k % kCycleSpoilings);
    const CycleInputs in = good_cycle(k, start);
    CycleInputs bad = in;
    const vamm::Status expected = spoil(bad, k % kCycleSpoilings);
    const Controller before = injected;
    REQUIRE(step(injected, bad) == expected);
    REQUIRE(injected.command().isZero(0.0));
    REQUIRE(same_controller_state(injected, before));

    REQUIRE(step(clean, in) == vamm::Status::Ok);
    REQUIRE(step(injected, in) == vamm::Status::Ok);
    REQUIRE(same_bytes(injected.command(), clean.command()));
    REQUIRE(same_controller_state(injected, clean));
  }
  // The compared runs moved: the robot was commanded and the admittance yielded to the push.
  CHECK(clean.command().norm() > 1e-3);
  CHECK(clean.admittance().error().position.norm() > 1e-5);
}

// Finite but absurd inputs: a coefficient whose square overflows (a reference twist of 1e300, a wrench, a
// pose, a configuration or a base reference) is refused with Status::NumericalFailure and a zero command
// before anything changes, and the next good cycle continues as if the bad one never came.
TEST_CASE("the controller refuses a finite input whose products overflow, commands zero, changes nothing") {
  using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>>;
  const vamm::Posed start = ee_pose_at_q0();
  Controller clean(make_wmm(), Controller::Config{});
  clean.reset(start);
  Controller injected = clean;
  // 1e300 squared is far beyond the largest double (1.8e308); so is 2e154 squared (4e308).
  const double huge_values[] = {1e300, -1e300, 2e154, std::numeric_limits<double>::max()};
  int k = 0;
  for (double huge : huge_values) {
    for (int which = 0; which < kCoefficients; ++which, ++k) {
      INFO("value " << huge << ", coefficient " << which);
      const CycleInputs in = good_cycle(k, start);
      CycleInputs bad = in;
      set_coefficient(bad, which, huge);
      const Controller before = injected;
      REQUIRE(step(injected, bad) == vamm::Status::NumericalFailure);
      REQUIRE(injected.command().isZero(0.0));
      REQUIRE(same_controller_state(injected, before));

      REQUIRE(step(clean, in) == vamm::Status::Ok);
      REQUIRE(step(injected, in) == vamm::Status::Ok);
      REQUIRE(same_bytes(injected.command(), clean.command()));
      REQUIRE(same_controller_state(injected, clean));
    }
  }
  CHECK(clean.command().norm() > 1e-3);  // the compared runs did move
}

TEST_CASE("large but representable inputs still run: the refusal is about overflow, not size") {
  using Controller = vamm::Controller<Wmm, vamm::VariableGains<double>>;
  const vamm::Posed start = ee_pose_at_q0();
  Controller controller(make_wmm(), Controller::Config{});
  controller.reset(start);
  CycleInputs in = good_cycle(1, start);
  in.twist(0) = 1e3;  // 1 km/s: absurd for the robot, but its square is representable
  REQUIRE(step(controller, in) == vamm::Status::Ok);
  // The velocity limits hold the command within the model's bounds (wheels 20 rad/s, Gen3 joints).
  const auto& limits = controller.model().input_velocity_limits();
  CHECK((controller.command().array().abs() <= limits.array() * (1 + 1e-12)).all());
}

namespace {

using Estimator = vamm::WrenchEstimator<double, 7>;

struct EstimatorInputs {
  Eigen::Matrix<double, 7, 1> measured;
  Eigen::Matrix<double, 7, 1> model;
  Eigen::Matrix<double, 6, 7> jacobian;
  double dt = 1e-3;
};

EstimatorInputs good_sample(int k, vamm::Chain<double, 7>& arm) {
  const double t = 1e-3 * k;
  Eigen::Matrix<double, 7, 1> q = vamm::gen3_q0<double>();
  q += 0.1 * Eigen::Matrix<double, 7, 1>::Constant(std::sin(2 * t));
  REQUIRE(arm.update(q) == vamm::Status::Ok);
  EstimatorInputs in;
  in.jacobian = arm.jacobian();
  vamm::Wrenchd wrench;
  wrench << 12 * std::cos(t), -5, 3 * std::sin(3 * t), 0.2, -0.1 * std::cos(t), 0.05;
  in.model << 1, -2, 0.5, 3, -0.2, 0.4, 0.1;
  in.model *= std::cos(t);
  in.measured = in.model - in.jacobian.transpose() * wrench;  // J^T f_ext = tau_model - tau_measured
  return in;
}

constexpr int kEstimatorSpoilings = 7 + 7 + 42 + 5;

vamm::Status spoil(EstimatorInputs& in, int which) {
  const double bad = bad_value(which);
  int i = which;
  if (i < 7) {
    in.measured(i) = bad;
  } else if ((i -= 7) < 7) {
    in.model(i) = bad;
  } else if ((i -= 7) < 42) {
    in.jacobian(i % 6, i / 6) = bad;
  } else {
    const double steps[] = {0.0, -1e-3, kNaN, kInf, -kInf};
    in.dt = steps[i - 42];
    return vamm::Status::InvalidTimeStep;
  }
  return vamm::Status::NonFiniteInput;
}

bool same_estimate(const Estimator& a, const Estimator& b) {
  return same_bytes(a.wrench(), b.wrench()) && same_bytes(a.raw_wrench(), b.raw_wrench()) &&
         a.sigma_min() == b.sigma_min() && a.damping() == b.damping();
}

vamm::Status update(Estimator& estimator, const EstimatorInputs& in) {
  return estimator.update(in.measured, in.model, in.jacobian, in.dt);
}

}  // namespace

TEST_CASE("the wrench estimator refuses every non-finite input and bad dt and leaves no trace") {
  vamm::Chain<double, 7> arm = vamm::gen3_chain<double>();
  Estimator clean;
  Estimator injected;
  for (int k = 0; k < 2 * kEstimatorSpoilings; ++k) {
    INFO("sample " << k << ", spoiling " << k % kEstimatorSpoilings);
    const EstimatorInputs in = good_sample(k, arm);
    EstimatorInputs bad = in;
    const vamm::Status expected = spoil(bad, k % kEstimatorSpoilings);
    const Estimator before = injected;
    REQUIRE(update(injected, bad) == expected);
    REQUIRE(same_estimate(injected, before));

    REQUIRE(update(clean, in) == vamm::Status::Ok);
    REQUIRE(update(injected, in) == vamm::Status::Ok);
    REQUIRE(same_estimate(injected, clean));
  }
  // The undamped, unfiltered estimate at the last sample is the wrench the test put in (the independent
  // check that the compared estimates were real ones).
  vamm::WrenchEstimatorConfig<double> exact;
  exact.cutoff_hz = 0.0;
  exact.damping_threshold = 0.0;
  Estimator unfiltered(exact);
  const EstimatorInputs last = good_sample(2 * kEstimatorSpoilings - 1, arm);
  REQUIRE(update(unfiltered, last) == vamm::Status::Ok);
  const double t = 1e-3 * (2 * kEstimatorSpoilings - 1);
  vamm::Wrenchd wrench;
  wrench << 12 * std::cos(t), -5, 3 * std::sin(3 * t), 0.2, -0.1 * std::cos(t), 0.05;
  CHECK((unfiltered.raw_wrench() - wrench).norm() < 1e-9);
}

namespace {

using Sequencer = vamm::DoorSequencer<double, 4>;

vamm::Posed door_start_pose() {
  const double pi = std::acos(-1.0);
  return vamm::Posed{Eigen::Vector3d(0.738, -0.025, 1.195), vamm::from_euler_xyz(-pi / 2, pi / 2, -pi / 2)};
}

bool same_sequencer(const Sequencer& a, const Sequencer& b) {
  return a.phase() == b.phase() && a.time() == b.time() && a.phase_time() == b.phase_time() &&
         same_pose(a.ee_pose(), b.ee_pose()) && same_bytes(a.ee_twist(), b.ee_twist()) &&
         same_bytes(a.base_pose(), b.base_pose()) && same_bytes(a.base_rate(), b.base_rate()) &&
         a.lever_reference() == b.lever_reference() && a.door_reference() == b.door_reference();
}

// The events a perfect robot reports: the grasp once in C, the latch once D has pressed half way.
vamm::DoorEvents events_for(const Sequencer& s) {
  vamm::DoorEvents e;
  e.grasp_engaged = s.phase() == vamm::DoorPhase::Grasp;
  e.latch_released = s.phase() == vamm::DoorPhase::Press && s.phase_time() > 0.5;
  return e;
}

}  // namespace

TEST_CASE("the door sequencer refuses a bad dt with zero rates and continues as if it never came") {
  Sequencer clean{vamm::Door<double>()};
  // Before a plan there is nothing to follow: zero rates, InvalidConfiguration, nothing changes.
  REQUIRE(clean.update(vamm::DoorEvents{}, 1e-3) == vamm::Status::InvalidConfiguration);
  REQUIRE(clean.ee_twist().isZero(0.0));
  REQUIRE(clean.base_rate().isZero(0.0));
  REQUIRE(clean.time() == 0.0);

  // A plan from a non-finite start or goal is refused and leaves the sequencer idle.
  for (int i = 0; i < 7 + 3 + 2; ++i) {
    vamm::Posed ee = door_start_pose();
    Eigen::Vector3d base = Eigen::Vector3d::Zero();
    Eigen::Vector2d goal(1.0, 0.0);
    const double bad = bad_value(i);
    if (i < 3)
      ee.position(i) = bad;
    else if (i < 7)
      ee.orientation.coeffs()(i - 3) = bad;
    else if (i < 10)
      base(i - 7) = bad;
    else
      goal(i - 10) = bad;
    REQUIRE(clean.plan(ee, base, goal) == vamm::PlanStatus::NonFiniteInput);
    REQUIRE(clean.phase() == vamm::DoorPhase::Idle);
  }

  REQUIRE(clean.plan(door_start_pose(), Eigen::Vector3d::Zero()) == vamm::PlanStatus::Ok);
  Sequencer injected = clean;
  const double bad_steps[] = {0.0, -1e-3, kNaN, kInf, -kInf};
  int cycles = 0;
  while (!clean.finished() && cycles < 60000) {
    INFO("cycle " << cycles << " in phase " << vamm::to_string(clean.phase()));
    const Sequencer before = injected;
    REQUIRE(injected.update(events_for(injected), bad_steps[cycles % 5]) == vamm::Status::InvalidTimeStep);
    REQUIRE(injected.ee_twist().isZero(0.0));
    REQUIRE(injected.base_rate().isZero(0.0));
    REQUIRE(injected.phase() == before.phase());
    REQUIRE(injected.time() == before.time());
    REQUIRE(same_pose(injected.ee_pose(), before.ee_pose()));
    REQUIRE(same_bytes(injected.base_pose(), before.base_pose()));

    REQUIRE(clean.update(events_for(clean), 1e-3) == vamm::Status::Ok);
    REQUIRE(injected.update(events_for(injected), 1e-3) == vamm::Status::Ok);
    REQUIRE(same_sequencer(injected, clean));
    ++cycles;
  }
  // The whole task was run through, A or B to E and done, with a bad dt before every cycle.
  CHECK(clean.phase() == vamm::DoorPhase::Done);
  CHECK(clean.door_reference() == Approx(clean.parameters().trajectory.swing_angle));
}
