// The firmware cycle in float (a Cortex-M7's single-precision path).
#include "controller_cycle.hpp"

extern "C" int vamm_firmware_init_float() { return vamm_firmware::init<float>(); }

extern "C" int vamm_firmware_cycle_float(const float* q, const float* f_ext, const float* ee_pose,
                                         const float* ee_twist, const float* base_ref, const float* base_rate,
                                         float dt, float* command) {
  return vamm_firmware::cycle(q, f_ext, ee_pose, ee_twist, base_ref, base_rate, dt, command);
}
