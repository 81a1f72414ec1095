/// @file
/// Guards between the servo law and the robot: slow-down and halt by the condition number with
/// hysteresis, and a watchdog on the age of the last command. `noexcept`, allocation-free,
/// never non-finite.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallax/core/types.hpp"
#include "parallax/detail/require.hpp"

namespace parallax::control {

/// Slow-down and halt by the condition number κ of the task Jacobian, with hysteresis (as
/// MoveIt Servo does): scale 1 below `slow_down`, falling linearly to 0 at `halt`; once halted,
/// motion resumes only when κ drops below `resume` (< halt).
template <class S>
class ConditionGuard {
 public:
  ConditionGuard(S slow_down = S(1e3), S halt = S(1e4), S resume = S(5e3))
      : slow_(slow_down), halt_(halt), resume_(resume) {
    parallax::detail::require(
        "parallax::control::",
        is_finite(slow_down) && slow_down >= S(1) && slow_down < halt && is_finite(halt),
        "ConditionGuard: need 1 <= slow_down < halt, finite");
    parallax::detail::require("parallax::control::", resume <= halt && resume > S(0),
                              "ConditionGuard: resume must be in (0, halt] (the hysteresis)");
  }

  /// The factor to multiply the command by for condition number `kappa`. A condition number
  /// is ≥ 1: +inf halts (degenerate), NaN halts (non_finite_input), anything below 1 halts
  /// (invalid_argument); after any halt, motion resumes only at a valid κ below `resume`.
  /// `status` (optional) gets ok, saturated (slowing down) or the halt's reason.
  S scale(S kappa, Status* status = nullptr) noexcept {
    Status st = Status::ok;
    S k = S(1);
    const bool valid = kappa >= S(1);  // false for NaN
    if (!valid || kappa >= halt_) halted_ = true;
    if (halted_ && valid && kappa < resume_) halted_ = false;
    if (halted_) {
      k = S(0);
      st = kappa != kappa ? Status::non_finite_input
           : !valid       ? Status::invalid_argument
                          : Status::degenerate;
    } else if (kappa > slow_) {
      k = std::max(S(0), (halt_ - kappa) / (halt_ - slow_));
      st = Status::saturated;
    }
    if (status) *status = st;
    return k;
  }
  bool halted() const noexcept { return halted_; }

 private:
  S slow_, halt_, resume_;
  bool halted_ = false;
};

/// Fires when no fresh input came within `timeout` [s]. Times are of the caller's monotonic
/// clock, the one `kick` is given when the input arrives (never a timestamp the input
/// carries: docs/conventions.md, "Time"). A time before the last kick means the clock went
/// back or was kicked from another clock: the watchdog then counts as expired, age +inf, so
/// no time value can keep it quiet.
template <class S>
class Watchdog {
 public:
  explicit Watchdog(S timeout) : timeout_(timeout) {
    parallax::detail::require("parallax::control::", is_finite(timeout) && timeout > S(0),
                              "Watchdog: timeout must be finite and > 0 [s]");
  }
  /// Fresh input at `t`; a non-finite t is ignored.
  void kick(S t) noexcept {
    if (is_finite(t)) {
      last_ = t;
      armed_ = true;
    }
  }
  /// True when never kicked, `t` is non-finite or before the last kick, or the last kick is
  /// more than `timeout` before `t`.
  bool expired(S t) const noexcept { return !(age(t) <= timeout_); }
  /// t − last kick [s]; +inf when never kicked, `t` non-finite or before the last kick.
  S age(S t) const noexcept {
    if (!armed_ || !is_finite(t) || t < last_) return std::numeric_limits<S>::infinity();
    const S a = t - last_;
    return is_finite(a) ? a : std::numeric_limits<S>::infinity();
  }

 private:
  S timeout_;
  S last_ = S(0);
  bool armed_ = false;
};

}  // namespace parallax::control
