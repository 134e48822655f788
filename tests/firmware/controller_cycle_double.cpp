// The firmware cycle in double (the Cortex-M7's FPv5-D16 has double precision in hardware).
#include "controller_cycle.hpp"

extern "C" int vamm_firmware_init_double() { return vamm_firmware::init<double>(); }

extern "C" int vamm_firmware_cycle_double(const double* q, const double* f_ext, const double* ee_pose,
                                          const double* ee_twist, const double* base_ref,
                                          const double* base_rate, double dt, double* command) {
  return vamm_firmware::cycle(q, f_ext, ee_pose, ee_twist, base_ref, base_rate, dt, command);
}
