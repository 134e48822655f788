// The allocation controls: an empty loop must count 0, a loop that allocates through operator new and
// through Eigen (std::malloc) must count both. Without them a zero elsewhere would prove nothing.
#include <Eigen/Core>
#include <memory>

#include "bench_support.hpp"

namespace {

void BM_AllocationControl_none(benchmark::State& state) {
  double x = 1.0;
  const vamm::bench::AllocationProbe probe;
  for (auto _ : state) {
    benchmark::DoNotOptimize(x);
    x += 1.0;
  }
  probe.report(state, vamm::bench::Role::Ours);
}

void BM_AllocationControl_allocates(benchmark::State& state) {
  const vamm::bench::AllocationProbe probe;
  for (auto _ : state) {
    auto boxed = std::make_unique<double>(1.0);
    Eigen::VectorXd dynamic = Eigen::VectorXd::Constant(8, *boxed);
    benchmark::DoNotOptimize(boxed.get());
    benchmark::DoNotOptimize(dynamic.data());
  }
  probe.report(state, vamm::bench::Role::NegativeControl);
}

}  // namespace

BENCHMARK(BM_AllocationControl_none)->Name("BM_AllocationControl/none");
BENCHMARK(BM_AllocationControl_allocates)->Name("BM_AllocationControl/allocates");
