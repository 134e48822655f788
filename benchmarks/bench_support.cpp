#include "bench_support.hpp"

#include <cstdio>
#include <exception>
#include <utility>
#include <vector>

namespace vamm::bench {

const char* role_label(Role role) noexcept {
  switch (role) {
    case Role::Ours:
      return "ours";
    case Role::Peer:
      return "peer";
    case Role::NegativeControl:
      return "negative control";
  }
  return "";
}

void AllocationProbe::report(benchmark::State& state, Role role) const {
  const AllocationCount end = allocation_count();
  const auto per_iteration = benchmark::Counter::kAvgIterations;
  state.counters["allocs"] = benchmark::Counter(double(end.heap - start_.heap), per_iteration);
  state.counters["new"] = benchmark::Counter(double(end.operator_new - start_.operator_new), per_iteration);
  state.SetLabel(role_label(role));
}

namespace {

std::vector<CrossCheck>& cross_checks() {
  static std::vector<CrossCheck> checks;
  return checks;
}

std::string& urdf_path() {
  static std::string path = VAMM_SOURCE_DIR "/sim/models/gen3/gen3.urdf";
  return path;
}

}  // namespace

bool add_cross_check(std::string name, std::function<std::string()> run) {
  cross_checks().push_back(CrossCheck{std::move(name), std::move(run)});
  return true;
}

int run_cross_checks() {
  int failures = 0;
  for (const CrossCheck& check : cross_checks()) {
    std::string problem;
    try {
      problem = check.run();
    } catch (const std::exception& error) {
      problem = error.what();
    }
    std::printf("cross-check %-40s %s%s\n", check.name.c_str(),
                problem.empty() ? "ok" : "FAILED: ", problem.c_str());
    failures += problem.empty() ? 0 : 1;
  }
  std::fflush(stdout);
  return failures;
}

const std::string& gen3_urdf_path() { return urdf_path(); }
void set_gen3_urdf_path(std::string path) { urdf_path() = std::move(path); }

}  // namespace vamm::bench
