#include <catch2/catch.hpp>

#include <string>

#include "vamm/vamm.hpp"

TEST_CASE("a failed validation names the field, the value and the reason") {
  const vamm::Validation bad = vamm::Validation::failure("stiffness[2]", -1.5, "must be >= 0");
  REQUIRE_FALSE(bad.valid());
  try {
    vamm::require(bad);
    FAIL("require() did not throw");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()) == "vamm: stiffness[2] = -1.5: must be >= 0");
  }
}

TEST_CASE("a valid configuration passes require() silently") {
  REQUIRE(vamm::Validation{}.valid());
  REQUIRE_NOTHROW(vamm::require(vamm::Validation{}));
}

TEST_CASE("status names are distinct and only Ok is ok") {
  using vamm::Status;
  CHECK(vamm::ok(Status::Ok));
  CHECK_FALSE(vamm::ok(Status::NonFiniteInput));
  CHECK(std::string(vamm::to_string(Status::InvalidTimeStep)) == "invalid time step");
  CHECK(std::string(vamm::to_string(Status::NonFiniteInput)) != vamm::to_string(Status::NumericalFailure));
}

TEST_CASE("the version macros agree with the version string") {
  const std::string expected = std::to_string(VAMM_VERSION_MAJOR) + "." + std::to_string(VAMM_VERSION_MINOR) +
                               "." + std::to_string(VAMM_VERSION_PATCH);
  CHECK(expected == VAMM_VERSION_STRING);
}
