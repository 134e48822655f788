// vamm_benchmarks: the cross-checks first, then Google Benchmark. Exits non-zero when a cross-check
// fails, a case reports an error, one of ours allocates, or the negative control does not (which
// would mean the counting is broken and every zero above it meaningless).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "bench_support.hpp"

namespace {

class CheckingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& run : runs) check(run);
  }
  int failures() const noexcept { return failures_; }

 private:
  void check(const Run& run) {
    const std::string name = run.benchmark_name();
    if (run.error_occurred) return fail(name, "reported an error: " + run.error_message);
    // Per-iteration counts; a standard deviation of a nonzero count may be 0, so it is not checked.
    if (run.run_type == Run::RT_Aggregate && run.aggregate_name != "mean" && run.aggregate_name != "median")
      return;
    const auto allocs = run.counters.find("allocs");
    if (allocs == run.counters.end()) return fail(name, "has no allocation count");
    const double per_iteration = allocs->second.value;
    if (run.report_label == vamm::bench::role_label(vamm::bench::Role::Ours) && per_iteration != 0.0)
      return fail(name, "allocates " + std::to_string(per_iteration) + " times per iteration");
    // The negative control makes one operator new and one Eigen (std::malloc) allocation per iteration.
    if (run.report_label == vamm::bench::role_label(vamm::bench::Role::NegativeControl)) {
      const auto news = run.counters.find("new");
      const double new_per_iteration = news == run.counters.end() ? 0.0 : news->second.value;
      if (!(new_per_iteration >= 1.0)) return fail(name, "counted no operator new: the counting is broken");
      if (!(per_iteration >= new_per_iteration + 1.0))
        return fail(name, "missed the std::malloc of Eigen: the counting is broken");
    }
  }

  void fail(const std::string& name, const std::string& what) {
    std::fprintf(stderr, "FAILED: %s %s\n", name.c_str(), what.c_str());
    ++failures_;
  }

  int failures_ = 0;
};

std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line))
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> arguments;
  for (int i = 0; i < argc; ++i) {
    if (std::strncmp(argv[i], "--urdf=", 7) == 0)
      vamm::bench::set_gen3_urdf_path(argv[i] + 7);
    else
      arguments.push_back(argv[i]);
  }
  int count = static_cast<int>(arguments.size());
  benchmark::Initialize(&count, arguments.data());
  if (benchmark::ReportUnrecognizedArguments(count, arguments.data())) return 2;

  benchmark::AddCustomContext("cpu_model", cpu_model());
  benchmark::AddCustomContext("compiler", VAMM_BENCH_COMPILER);
  benchmark::AddCustomContext("cxx_flags", VAMM_BENCH_FLAGS);

  const int cross_check_failures = vamm::bench::run_cross_checks();
  CheckingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  const int failures = cross_check_failures + reporter.failures();
  if (failures > 0) std::fprintf(stderr, "vamm_benchmarks: %d check(s) failed\n", failures);
  return failures > 0 ? 1 : 0;
}
