// One full controller cycle as robot firmware runs it: the Gen3 on a mecanum base, variable admittance,
// prioritized resolution with adaptive damping and velocity limits, for a scalar type S. The objects live
// in static storage (a firmware image has no heap); each call is one 1 kHz cycle. A firmware image picks
// its scalar; controller_cycle_float.cpp and controller_cycle_double.cpp build one each, as separate
// translation units that compile side by side.
#pragma once

#include <new>

#include <vamm/vamm.hpp>

namespace vamm_firmware {

template <typename S>
using Wmm = vamm::MobileManipulator<vamm::MecanumBase<S>, vamm::Chain<S, 7>>;
template <typename S>
using VariableController = vamm::Controller<Wmm<S>, vamm::VariableGains<S>, 3>;

// A Clearpath-Ridgeback-sized mecanum base (REFERENCE numbers), arm mounted 0.3 m above the floor.
template <typename S>
VariableController<S> make_controller() {
  const Wmm<S> model(vamm::MecanumBase<S>(S(0.0759), S(0.319), S(0.2755)), vamm::gen3_chain<S>(),
                     vamm::mount_from_xyz_yaw(S(0.1), S(0), S(0.3), S(0)), S(15));
  typename VariableController<S>::Config config;
  config.admittance = vamm::paper_variable_parameters<S>();
  return VariableController<S>(model, config);
}

// Static storage, constructed once by the init entry point, so that a cycle never constructs anything.
template <typename S>
struct ControllerSlot {
  alignas(VariableController<S>) unsigned char bytes[sizeof(VariableController<S>)];
  bool constructed = false;
};

template <typename S>
ControllerSlot<S> slot;

template <typename S>
VariableController<S>& controller() {
  return *std::launder(reinterpret_cast<VariableController<S>*>(slot<S>.bytes));
}

template <typename S>
int init() {
  if (!slot<S>.constructed) new (slot<S>.bytes) VariableController<S>(make_controller<S>());
  slot<S>.constructed = true;
  return controller<S>().validate().valid() ? 0 : -1;
}

// q (10), f_ext (6), EE reference pose [x y z qw qx qy qz] + twist (6), base reference (3) + rate (3)
// in; wheel speeds and joint speeds (11) out. Returns the vamm::Status as an integer.
template <typename S>
int cycle(const S* q, const S* f_ext, const S* ee_pose, const S* ee_twist, const S* base_ref,
          const S* base_rate, S dt, S* command) {
  using Vec3 = Eigen::Matrix<S, 3, 1>;
  const vamm::Pose<S> reference{Vec3(ee_pose[0], ee_pose[1], ee_pose[2]),
                                Eigen::Quaternion<S>(ee_pose[3], ee_pose[4], ee_pose[5], ee_pose[6])};
  VariableController<S>& c = controller<S>();
  const vamm::Status status =
      c.step(Eigen::Map<const Eigen::Matrix<S, 10, 1>>(q), Eigen::Map<const vamm::Wrench<S>>(f_ext),
             reference, Eigen::Map<const vamm::Twist<S>>(ee_twist), Eigen::Map<const Vec3>(base_ref),
             Eigen::Map<const Vec3>(base_rate), dt);
  Eigen::Map<Eigen::Matrix<S, 11, 1>> out(command);
  out = c.command();
  return static_cast<int>(status);
}

}  // namespace vamm_firmware

// The image's entry points, one pair per scalar type (defined in controller_cycle_<scalar>.cpp): init
// constructs the controller in static storage once (0 if valid); cycle runs one control cycle.
extern "C" {
int vamm_firmware_init_float();
int vamm_firmware_init_double();
int vamm_firmware_cycle_float(const float* q, const float* f_ext, const float* ee_pose, const float* ee_twist,
                              const float* base_ref, const float* base_rate, float dt, float* command);
int vamm_firmware_cycle_double(const double* q, const double* f_ext, const double* ee_pose,
                               const double* ee_twist, const double* base_ref, const double* base_rate,
                               double dt, double* command);
}
