#pragma once
// Letting the lever go once the latch has (beyond the paper, off by default). Pressing a lever handle
// to its stop and holding it there through the whole swing asks more of the wrist than the door does:
// the latch lets go at its release angle, and once the door has opened far enough for the bolt to clear
// the strike the handle may turn back up, as a person lets it go. With a rigid grasp on the bar the
// gripper turns back with it. From the instant the latch lets go, the lever reference
//   stops:   the press decelerates to rest over stop_duration T, phi' = v (1 - tau / T)^2 from the
//            press's rate v, so the reference's rate stays continuous; the lever ends v T / 3 further on;
//   holds:   there, until the door reference has opened past clear_door_angle (the bolt off the strike);
//   returns: by a minimum-jerk move to rest_angle over return_duration, short of the lever's upper stop,
//            so that the gripper does not press the bar into it (a planned angle at the stop itself meets
//            the stop wherever the plan's geometry is off by a millimetre).
// Why it matters: the lever's return spring is held partly as torque at the tool, in the share
// K_O / (K_O + K_P r^2) of the rotational and translational admittances at the grasp radius r; turned
// back from the throw to rest_angle, the spring holds preload + rate * rest_angle instead of
// preload + rate * throw for the rest of the swing.
#include <cmath>

#include "vamm/detail/minimum_jerk.hpp"
#include "vamm/error.hpp"
#include "vamm/status.hpp"

namespace vamm {

template <typename Scalar_>
struct LeverReleaseParameters {
  using Scalar = Scalar_;
  bool enabled = false;                             // off: the lever stays at the plan's throw through E
  Scalar stop_duration = Scalar(0.3);               // the press's deceleration after the latch lets go [s]
  Scalar clear_door_angle = Scalar(0.03490658504);  // 2 deg: the bolt off the strike [rad]
  Scalar rest_angle = Scalar(0.25);                 // where the lever returns to, clear of its stop [rad]
  Scalar return_duration = Scalar(1.5);             // [s]

  Validation validate() const noexcept {
    if (!detail::finite_positive(stop_duration))
      return Validation::failure("lever_release.stop_duration", double(stop_duration),
                                 "must be finite and > 0");
    if (!(clear_door_angle >= Scalar(0)) || !std::isfinite(clear_door_angle))
      return Validation::failure("lever_release.clear_door_angle", double(clear_door_angle),
                                 "must be finite and >= 0");
    if (!(rest_angle >= Scalar(0)) || !std::isfinite(rest_angle))
      return Validation::failure("lever_release.rest_angle", double(rest_angle),
                                 "must be finite and >= 0");
    if (!detail::finite_positive(return_duration))
      return Validation::failure("lever_release.return_duration", double(return_duration),
                                 "must be finite and > 0");
    return Validation{};
  }
};

// The lever reference's profile after the latch lets go: begin() at that instant, update() every
// cycle with the door reference, profile() for the lever angle, rate and acceleration.
template <typename Scalar_>
class LeverRelease {
 public:
  using Scalar = Scalar_;
  using Parameters = LeverReleaseParameters<Scalar>;
  using Profile = detail::MinimumJerk<Scalar>;

  explicit LeverRelease(const Parameters& parameters = Parameters())
      : parameters_(parameters), validation_(parameters.validate()) {
    require(validation_);
  }

  Validation validate() const noexcept { return validation_; }
  const Parameters& parameters() const noexcept { return parameters_; }

  void reset() noexcept {
    begun_ = false;
    returning_ = false;
  }

  // The latch let go at time, with the lever reference at pressed (its angle and rate then; a
  // finished press has rate 0). Once begun, later calls change nothing until reset(). A non-finite
  // time, angle or rate is refused (NonFiniteInput) and the release does not begin.
  Status begin(Scalar time, const Profile& pressed) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (!std::isfinite(time) || !std::isfinite(pressed.progress) || !std::isfinite(pressed.rate))
      return Status::NonFiniteInput;
    if (begun_) return Status::Ok;
    begun_ = true;
    start_ = time;
    from_ = pressed.progress;
    rate_ = pressed.rate > Scalar(0) ? pressed.rate : Scalar(0);
    return Status::Ok;
  }

  // Starts the return once the press has stopped and the door reference has passed the clear angle.
  // A non-finite time or door reference is refused (NonFiniteInput) and changes nothing.
  Status update(Scalar time, Scalar door_reference) noexcept {
    if (!validation_.valid()) return Status::InvalidConfiguration;
    if (!std::isfinite(time) || !std::isfinite(door_reference)) return Status::NonFiniteInput;
    if (!begun_ || returning_) return Status::Ok;
    if (time - start_ < parameters_.stop_duration || door_reference < parameters_.clear_door_angle)
      return Status::Ok;
    returning_ = true;
    return_start_ = time;
    return Status::Ok;
  }

  bool begun() const noexcept { return begun_; }
  bool returning() const noexcept { return returning_; }
  // The return is over by time: the lever reference stands at rest_angle from then on.
  bool returned(Scalar time) const noexcept {
    return returning_ && time - return_start_ >= parameters_.return_duration;
  }
  // Where the stopped press holds the lever: v T / 3 past the angle at which the latch let go.
  Scalar held_angle() const noexcept { return from_ + rate_ * parameters_.stop_duration / Scalar(3); }

  // The lever angle (progress), rate and acceleration at time (after begin()).
  Profile profile(Scalar time) const noexcept {
    if (returning_) {
      const Profile m = detail::minimum_jerk(time - return_start_, parameters_.return_duration);
      const Scalar travel = parameters_.rest_angle - held_angle();
      return Profile{held_angle() + travel * m.progress, travel * m.rate, travel * m.acceleration};
    }
    // The share of the stop still to come, 1 - tau / T, clamped to [0, 1].
    const Scalar duration = parameters_.stop_duration;
    const Scalar elapsed = time - start_;
    Scalar left = Scalar(1) - elapsed / duration;
    if (!(left > Scalar(0))) left = Scalar(0);
    if (left > Scalar(1)) left = Scalar(1);
    const Scalar travel = rate_ * duration / Scalar(3);
    return Profile{from_ + travel * (Scalar(1) - left * left * left), rate_ * left * left,
                   Scalar(-2) * rate_ * left / duration};
  }

 private:
  Parameters parameters_;
  Validation validation_;
  bool begun_ = false;
  bool returning_ = false;
  Scalar start_ = Scalar(0);
  Scalar from_ = Scalar(0);
  Scalar rate_ = Scalar(0);
  Scalar return_start_ = Scalar(0);
};

}  // namespace vamm
