/// @file
/// Twist limits between the servo law and the robot: saturation by norm and per axis, keeping
/// the direction, with acceleration limits. `noexcept`, allocation-free, never non-finite. The
/// condition-number guard and the watchdog are in control/guards.hpp, the joint limits in
/// robot/joint_limits.hpp; this header still includes both for code written against 0.1.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallax/core/types.hpp"
#include "parallax/detail/require.hpp"

namespace parallax::control {

namespace detail {

/// The factor k ≤ 1 with ‖k·(a, b, c)‖ ≤ limit, computed without overflow for any finite
/// input (the norm of (1e200, 1e200, 0) overflows; its direction must still be kept).
template <class S>
S norm_scale(S limit, S a, S b, S c) noexcept {
  const S m = std::max(std::abs(a), std::max(std::abs(b), std::abs(c)));
  if (!(m > S(0))) return S(1);
  const S r = std::sqrt((a / m) * (a / m) + (b / m) * (b / m) + (c / m) * (c / m));  // [1, √3]
  if (m <= limit / r) return S(1);
  return (limit / m) / r;
}
}  // namespace detail

/// Camera / sensor twist limits [m/s, rad/s, m/s², rad/s²]. Saturation scales the whole twist
/// by one factor, so its direction is kept; acceleration limiting does the same to the change.
template <class S>
struct TwistLimits {
  S max_linear = S(0.25);  ///< ‖v‖ bound [m/s]
  S max_angular = S(1.0);  ///< ‖ω‖ bound [rad/s]
  Vec6<S> max_axis = Vec6<S>::Constant(std::numeric_limits<S>::infinity());  ///< per component
  S max_linear_acceleration = std::numeric_limits<S>::infinity();  ///< ‖Δv‖/Δt bound [m/s²]
  S max_angular_acceleration = std::numeric_limits<S>::infinity();  ///< ‖Δω‖/Δt bound [rad/s²]

  void validate() const {
    parallax::detail::require("parallax::control::", max_linear > S(0) && max_angular > S(0),
                              "TwistLimits: max_linear and max_angular must be > 0");
    parallax::detail::require("parallax::control::", (max_axis.array() > S(0)).all(),
                              "TwistLimits: max_axis must be > 0");
    parallax::detail::require(
        "parallax::control::", max_linear_acceleration > S(0) && max_angular_acceleration > S(0),
        "TwistLimits: accelerations must be > 0 (+inf: unlimited)");
  }

  /// Saturates `v` in place; returns ok, saturated (scaled: the direction is kept for every
  /// finite input, however large), or non_finite_input (zeroed).
  Status saturate(Twist<S>& v) const noexcept {
    if (!all_finite(v)) {
      v.setZero();
      return Status::non_finite_input;
    }
    S k = std::min(detail::norm_scale(max_linear, v(0), v(1), v(2)),
                   detail::norm_scale(max_angular, v(3), v(4), v(5)));
    for (int i = 0; i < 6; ++i)
      if (std::abs(v(i)) > max_axis(i)) k = std::min(k, max_axis(i) / std::abs(v(i)));
    if (k < S(1)) {
      v *= k;
      return Status::saturated;
    }
    return Status::ok;
  }

  /// Saturates `v` and limits its change from `previous` (itself saturated first) over `dt`
  /// [s]; a non-finite command becomes a stop that still respects the acceleration limit.
  /// Never skips the acceleration limit: a non-finite `previous` counts as zero
  /// (non_finite_input); a non-finite or non-positive dt holds the previous twist
  /// (invalid_argument) — no change, so no acceleration. Returns ok, saturated,
  /// non_finite_input or invalid_argument.
  Status limit(Twist<S>& v, const Twist<S>& previous, S dt) const noexcept {
    Status st = saturate(v);
    Twist<S> prev = previous;
    if (saturate(prev) == Status::non_finite_input) st = Status::non_finite_input;
    if (!(is_finite(dt) && dt > S(0))) {
      v = prev;
      return Status::invalid_argument;
    }
    const Twist<S> d = v - prev;  // both saturated: finite
    if (!(max_linear_acceleration * dt >= std::numeric_limits<S>::min() &&
          max_angular_acceleration * dt >= std::numeric_limits<S>::min())) {
      v = prev;  // a change below the smallest normal number: none (dt is subnormal)
      return st == Status::ok ? Status::saturated : st;
    }
    const S k = std::min(detail::norm_scale(max_linear_acceleration * dt, d(0), d(1), d(2)),
                         detail::norm_scale(max_angular_acceleration * dt, d(3), d(4), d(5)));
    if (k < S(1)) {
      v = prev + k * d;
      if (st == Status::ok) st = Status::saturated;
    }
    return st;
  }
};

}  // namespace parallax::control

// 0.1 kept the guards and the joint limits here (CHANGELOG.md).
#include "parallax/control/guards.hpp"
#include "parallax/robot/joint_limits.hpp"
