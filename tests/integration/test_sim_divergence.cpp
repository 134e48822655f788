// A diverging simulation is an error, not MuJoCo 2.2's silent reset with a warning counter.
#include <catch2/catch.hpp>

#include <string>

#include "vamm/sim/simulation.hpp"

namespace {

// A 1 g bead on a 1e9 N/m spring, integrated by explicit Euler at 10 ms: omega h = 1e4, far beyond the
// stability limit of 2, so the oscillation grows by orders of magnitude every step.
const char* kUnstable = R"(
<mujoco>
  <option timestep="0.01" integrator="Euler"/>
  <worldbody>
    <body>
      <joint name="spring" type="slide" axis="1 0 0" stiffness="1e9" springref="0.01"/>
      <geom type="sphere" size="0.01" mass="0.001"/>
    </body>
  </worldbody>
</mujoco>)";

}  // namespace

TEST_CASE("a diverging model throws DivergenceError instead of being reset silently") {
  vamm::sim::Physics physics = vamm::sim::Physics::from_xml(kUnstable, "unstable.xml");
  int steps = 0;
  try {
    for (; steps < 1000; ++steps) physics.step();
    FAIL("the unstable model ran 1000 steps without an error");
  } catch (const vamm::sim::DivergenceError& e) {
    const std::string message = e.what();
    CHECK(message.find("unstable.xml") != std::string::npos);
    CHECK(message.find("diverged") != std::string::npos);
  }
  CHECK(steps < 20);
  CHECK(physics.diverged());
  // It stays refused until the caller resets on purpose.
  CHECK_THROWS_AS(physics.step(), vamm::sim::DivergenceError);
  physics.reset();
  CHECK_FALSE(physics.diverged());
  CHECK_NOTHROW(physics.step());
}

TEST_CASE("the WMM harness reports divergence from its step, with the time it happened") {
  vamm::sim::SimulationOptions options;
  options.models_dir = std::string(VAMM_SOURCE_DIR) + "/sim/models";
  vamm::sim::Simulation sim(vamm::sim::SceneSpec::hand_guiding(), options);
  for (int k = 0; k < 100; ++k) sim.step();
  vamm::sim::Vector6 absurd = vamm::sim::Vector6::Zero();
  absurd(2) = 1e30;  // no physical model survives this: qacc overflows MuJoCo's 1e10 bound
  sim.apply_tool_wrench(absurd);
  try {
    sim.step();
    FAIL("no divergence reported");
  } catch (const vamm::sim::DivergenceError& e) {
    CHECK(std::string(e.what()).find("t = 0.1") != std::string::npos);
  }
  CHECK_THROWS_AS(sim.step(), vamm::sim::DivergenceError);
  sim.reset();
  CHECK_NOTHROW(sim.step());
}
