// LeverRelease against its closed form: the stop phi' = v (1 - t / T)^2 integrated by hand,
// phi = phi_r + v T / 3 (1 - (1 - t / T)^3), its rate against central differences of its angle, and the
// minimum-jerk return s(u) = 10 u^3 - 15 u^4 + 6 u^5 to rest_angle.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include "vamm/lever_release.hpp"

namespace {

using Release = vamm::LeverRelease<double>;
using Profile = Release::Profile;

Profile pressed(double angle, double rate) {
  Profile p;
  p.progress = angle;
  p.rate = rate;
  return p;
}

}  // namespace

TEST_CASE("lever release: the stop, the hold and the return in closed form", "[lever_release]") {
  const vamm::LeverReleaseParameters<double> parameters;
  Release release(parameters);
  const double t0 = 10.0, angle = 0.62, rate = 0.4, stop = parameters.stop_duration;
  CHECK_FALSE(release.begun());
  release.begin(t0, pressed(angle, rate));
  release.begin(t0 + 0.1, pressed(0.0, 0.0));  // once begun, later calls change nothing
  for (const double t : {0.0, 0.05, 0.15, 0.25, stop, 0.6}) {
    CAPTURE(t);
    const double left = std::max(1.0 - t / stop, 0.0);
    const Profile p = release.profile(t0 + t);
    CHECK(p.progress == Approx(angle + rate * stop / 3 * (1 - left * left * left)).margin(1e-12));
    CHECK(p.rate == Approx(rate * left * left).margin(1e-12));
  }
  const double h = 1e-6;
  for (const double t : {0.05, 0.2}) {
    const Profile ahead = release.profile(t0 + t + h), behind = release.profile(t0 + t - h);
    CHECK((ahead.progress - behind.progress) / (2 * h) == Approx(release.profile(t0 + t).rate).epsilon(1e-6));
    CHECK((ahead.rate - behind.rate) / (2 * h) == Approx(release.profile(t0 + t).acceleration).epsilon(1e-6));
  }
  CHECK(release.held_angle() == Approx(angle + rate * stop / 3));

  // Held while the door is short of the clear angle, or the stop not yet over.
  release.update(t0 + 1.0, 0.5 * parameters.clear_door_angle);
  release.update(t0 + 0.5 * stop, parameters.clear_door_angle);
  CHECK_FALSE(release.returning());
  release.update(t0 + 1.0, parameters.clear_door_angle);
  REQUIRE(release.returning());
  const double held = release.held_angle(), duration = parameters.return_duration;
  for (const double u : {0.25, 0.5, 0.75}) {
    const double s = u * u * u * (10 - 15 * u + 6 * u * u);
    CHECK(release.profile(t0 + 1.0 + u * duration).progress ==
          Approx(held + (parameters.rest_angle - held) * s).margin(1e-12));
  }
  const Profile end = release.profile(t0 + 1.0 + duration + 1.0);
  CHECK(end.progress == Approx(parameters.rest_angle));
  CHECK(end.rate == 0.0);
  release.reset();
  CHECK_FALSE(release.begun());
  CHECK_FALSE(release.returning());
}

TEST_CASE("lever release: a finished press holds where it is; bad parameters are refused",
          "[lever_release]") {
  Release release;
  release.begin(2.0, pressed(0.785, 0.0));
  CHECK(release.profile(2.1).progress == 0.785);
  CHECK(release.profile(2.1).rate == 0.0);
  vamm::LeverReleaseParameters<double> p;
  p.clear_door_angle = std::nan("");
  CHECK(std::string(p.validate().field) == "lever_release.clear_door_angle");
  CHECK_THROWS_WITH(Release(p), Catch::Contains("lever_release.clear_door_angle"));
  p = vamm::LeverReleaseParameters<double>();
  p.return_duration = -1.0;
  CHECK(std::string(p.validate().field) == "lever_release.return_duration");
  // Non-finite input is refused and changes nothing: the release does not begin on a NaN rate, and once
  // begun a NaN door reference or time does not start the return.
  Release guarded;
  CHECK(guarded.begin(1.0, pressed(0.62, std::nan(""))) == vamm::Status::NonFiniteInput);
  const double infinite = std::numeric_limits<double>::infinity();
  CHECK(guarded.begin(infinite, pressed(0.62, 0.4)) == vamm::Status::NonFiniteInput);
  CHECK_FALSE(guarded.begun());
  REQUIRE(guarded.begin(1.0, pressed(0.62, 0.4)) == vamm::Status::Ok);
  CHECK(guarded.update(9.0, std::nan("")) == vamm::Status::NonFiniteInput);
  CHECK(guarded.update(std::nan(""), 1.0) == vamm::Status::NonFiniteInput);
  CHECK_FALSE(guarded.returning());
  CHECK(guarded.update(9.0, 1.0) == vamm::Status::Ok);
  CHECK(guarded.returning());
  // float: the same profile to single precision.
  vamm::LeverRelease<float> single;
  single.begin(0.0f, vamm::detail::MinimumJerk<float>{0.62f, 0.4f, 0.0f});
  // At t = T / 3: 1 - t / T = 2 / 3, so phi = 0.62 + (0.4 * 0.3 / 3) (1 - 8 / 27).
  CHECK(single.profile(0.1f).progress == Approx(0.62 + 0.04 * (1.0 - 8.0 / 27.0)).epsilon(1e-6));
}
