// Built against the installed package with -fno-exceptions -fno-rtti: the firmware-safe core must
// compile and run there, and report configuration errors through a Validation instead of throwing.
#include <cstdio>

#include <vamm/vamm.hpp>

int main() {
  const vamm::Validation bad = vamm::Validation::failure("stiffness", -1.0, "must be >= 0");
  vamm::require(bad);  // without exceptions: a no-op, the failure stays observable
  if (bad.valid()) return 1;
  std::printf("consumer: vamm %s built without exceptions; validation reports '%s'\n", VAMM_VERSION_STRING,
              bad.field);
  return 0;
}
