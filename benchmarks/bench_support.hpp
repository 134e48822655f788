#pragma once
// What every benchmark case shares: the allocation probe that reports heap allocations per iteration,
// the role of the case (ours must not allocate; the negative control must), and the cross-checks that
// run before any timing so that a peer returning early cannot pass for a fast one.
#include <benchmark/benchmark.h>

#include <functional>
#include <string>

#include "allocation_counter.hpp"

namespace vamm::bench {

enum class Role { Ours, Peer, NegativeControl };

// Label written into the console and JSON results; the checking reporter reads it back.
const char* role_label(Role role) noexcept;

// Counts allocations from its construction to report(), which sets the counters "allocs" (C allocator
// calls, Eigen's included) and "new" (operator new calls), both per iteration, and labels the role.
class AllocationProbe {
 public:
  AllocationProbe() noexcept : start_(allocation_count()) {}
  void report(benchmark::State& state, Role role) const;

 private:
  AllocationCount start_;
};

// A named comparison between two implementations on one input, run by main() before the timings;
// it returns an empty string when they agree, otherwise what differs.
struct CrossCheck {
  std::string name;
  std::function<std::string()> run;
};
bool add_cross_check(std::string name, std::function<std::string()> run);
int run_cross_checks();  // prints each verdict, returns the number of failures

// Every benchmark reads the URDF of the arm from here (main's --urdf= flag; the source tree's model
// by default).
const std::string& gen3_urdf_path();
void set_gen3_urdf_path(std::string path);

}  // namespace vamm::bench
