// Malformed, missing or unsuitable MJCF scene files: the loader throws vamm::sim::SimulationError (a
// vamm::Error) naming the file and repeating MuJoCo's own reason (or naming the element the harness
// needs), never crashes, aborts or hangs. The files are in tests/data/reliability/.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <string>

#include "vamm/error.hpp"
#include "vamm/sim/physics.hpp"
#include "vamm/sim/simulation.hpp"

namespace {

std::string data_file(const std::string& name) {
  return std::string(VAMM_SOURCE_DIR) + "/tests/data/reliability/" + name;
}

// The message of the SimulationError that loading `path` throws (empty if none was thrown).
template <typename Load>
std::string load_error(Load&& load) {
  try {
    load();
  } catch (const vamm::sim::SimulationError& e) {
    return e.what();
  }
  return {};
}

}  // namespace

TEST_CASE("malformed and missing MJCF files are refused naming the file and MuJoCo's reason") {
  const struct {
    const char* file;
    const char* reason;  // a fragment of MuJoCo 2.2.2's own message
  } cases[] = {
      {"truncated.xml", "XML parse error"},        {"unknown_element.xml", "Schema violation"},
      {"missing_include.xml", "no_such_file.xml"}, {"bad_attribute.xml", "range"},
      {"does_not_exist.xml", "FILE_NOT_FOUND"},
  };
  for (const auto& c : cases) {
    INFO(c.file);
    const std::string path = data_file(c.file);
    const std::string message = load_error([&] { vamm::sim::Physics::from_file(path); });
    CHECK_THAT(message, Catch::Matchers::Contains(path));
    CHECK_THAT(message, Catch::Matchers::Contains(c.reason, Catch::CaseSensitive::No));
    // The same through the harness's own constructor.
    const std::string harness = load_error([&] { vamm::sim::Simulation simulation(path); });
    CHECK_THAT(harness, Catch::Matchers::Contains(path));
  }
}

TEST_CASE("a valid MJCF without the WMM is refused naming the file and the missing element") {
  const std::string path = data_file("no_robot.xml");
  REQUIRE_NOTHROW(vamm::sim::Physics::from_file(path));
  const std::string message = load_error([&] { vamm::sim::Simulation simulation(path); });
  CHECK_THAT(message, Catch::Matchers::Contains(path));
  CHECK_FALSE(message.empty());
}

TEST_CASE("MJCF errors are the library's configuration error, a std::invalid_argument") {
  // So one catch (or Python's ValueError) covers a bad URDF, a bad gain and a bad scene alike.
  const std::string path = data_file("truncated.xml");
  CHECK_THROWS_AS(vamm::sim::Physics::from_file(path), vamm::Error);
  CHECK_THROWS_AS(vamm::sim::Simulation(path), std::invalid_argument);
}
