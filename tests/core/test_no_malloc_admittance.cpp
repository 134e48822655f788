// step() must not touch the heap. Eigen checks every allocation against a runtime flag when
// EIGEN_RUNTIME_NO_MALLOC is defined; its check is an eigen_assert, so assertions must be on even in a
// Release build, and eigen_assert throws here so that a forbidden allocation is caught as a test
// failure (the negative control below shows that it is caught). Thrown inside the noexcept step() it
// terminates the executable, which fails the test just as surely.
#undef NDEBUG
#define EIGEN_RUNTIME_NO_MALLOC
#include <limits>
#include <stdexcept>

struct EigenAssertion : std::runtime_error {
  using std::runtime_error::runtime_error;
};
#define eigen_assert(x)                 \
  do {                                  \
    if (!(x)) throw EigenAssertion(#x); \
  } while (false)

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "vamm/admittance.hpp"

namespace {

struct HeapForbidden {
  HeapForbidden() { Eigen::internal::set_is_malloc_allowed(false); }
  ~HeapForbidden() { Eigen::internal::set_is_malloc_allowed(true); }
};

template <typename Admittance>
void run_without_heap(Admittance& adm) {
  using S = typename Admittance::Scalar;
  vamm::Wrench<S> w;
  w << S(12), S(-3), S(5), S(0.2), S(-0.1), S(0.3);
  vamm::Pose<S> reference;
  vamm::Twist<S> reference_twist = vamm::Twist<S>::Constant(S(0.01));
  vamm::Status status = vamm::Status::Ok;
  {
    HeapForbidden guard;
    for (int k = 0; k < 1000; ++k) {
      reference.position.x() += S(1e-5);
      status = adm.step(reference, reference_twist, k % 300 < 150 ? w : vamm::Wrench<S>::Zero(), S(1e-3));
      if (status != vamm::Status::Ok) break;
    }
    w(0) = std::numeric_limits<S>::quiet_NaN();
    (void)adm.step(reference, reference_twist, w, S(1e-3));
  }
  CHECK(status == vamm::Status::Ok);
  CHECK(adm.compliant_pose().position.allFinite());
}

}  // namespace

TEST_CASE("negative control: a dynamic allocation with the heap forbidden is caught") {
  bool caught = false;
  try {
    HeapForbidden guard;
    Eigen::MatrixXd m(6, 6);
    m.setIdentity();
  } catch (const EigenAssertion&) {
    caught = true;
  }
  CHECK(caught);
}

TEST_CASE("step() of every gain law allocates nothing, in double and in float") {
  vamm::FixedAdmittance<double> fixed(vamm::paper_nominal_gains<double>());
  vamm::VariableAdmittance<double> variable(vamm::paper_variable_parameters<double>());
  vamm::EnergyTankAdmittance<double> tank(vamm::paper_tank_parameters<double>());
  vamm::EnergyTankAdmittance<float> tank_float(vamm::paper_tank_parameters<float>());
  REQUIRE_NOTHROW(run_without_heap(fixed));
  REQUIRE_NOTHROW(run_without_heap(variable));
  REQUIRE_NOTHROW(run_without_heap(tank));
  REQUIRE_NOTHROW(run_without_heap(tank_float));
}
