// Negative control of the firmware check: a translation unit that allocates must be rejected.
#include <vector>

extern "C" int vamm_firmware_cycle_float() {
  std::vector<float> buffer(16, 1.0f);
  return static_cast<int>(buffer.size());
}
