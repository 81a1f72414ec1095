/// @file
/// Limits between the servo law and the robot: twist saturation (by norm and per axis, keeping
/// the direction) with acceleration limits; joint velocity, acceleration and position limits
/// (braking toward a limit, stopping at it); slow-down and halt by the condition number with
/// hysteresis; a watchdog. All `noexcept`, allocation-free, and never non-finite.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallax/core/types.hpp"

namespace parallax::control {

namespace detail {
inline void require(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("parallax::control::" + what);
}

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
  S max_linear = S(0.25);    ///< ‖v‖ bound [m/s]
  S max_angular = S(1.0);    ///< ‖ω‖ bound [rad/s]
  Vec6<S> max_axis = Vec6<S>::Constant(std::numeric_limits<S>::infinity());  ///< per component
  S max_linear_acceleration = std::numeric_limits<S>::infinity();   ///< ‖Δv‖/Δt bound [m/s²]
  S max_angular_acceleration = std::numeric_limits<S>::infinity();  ///< ‖Δω‖/Δt bound [rad/s²]

  void validate() const {
    detail::require(max_linear > S(0) && max_angular > S(0),
                    "TwistLimits: max_linear and max_angular must be > 0");
    detail::require((max_axis.array() > S(0)).all(), "TwistLimits: max_axis must be > 0");
    detail::require(max_linear_acceleration > S(0) && max_angular_acceleration > S(0),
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
    const S k = std::min(
        detail::norm_scale(max_linear_acceleration * dt, d(0), d(1), d(2)),
        detail::norm_scale(max_angular_acceleration * dt, d(3), d(4), d(5)));
    if (k < S(1)) {
      v = prev + k * d;
      if (st == Status::ok) st = Status::saturated;
    }
    return st;
  }
};

/// Joint velocity, acceleration and position limits for N joints [rad, rad/s, rad/s²].
/// Toward a position limit a joint may move at most at the discrete braking speed
/// (`braking_speed`, ≈ √(2 a d): a braking curve that stops it at the limit with its
/// acceleration a, d the distance left) and never farther than the limit in one step; away
/// from it, freely.
template <class S, int N>
struct JointLimits {
  using Joints = Eigen::Matrix<S, N, 1>;
  // No limits are right for an unknown robot: the defaults are NaN, so a JointLimits that
  // was never filled in is refused by validate() every time, never by chance.
  Joints lower = nan_joints();             ///< position limits [rad]
  Joints upper = nan_joints();             ///< position limits [rad]
  Joints max_velocity = nan_joints();      ///< > 0 [rad/s]
  Joints max_acceleration = nan_joints();  ///< > 0 [rad/s²]
  static Joints nan_joints() noexcept { return Joints::Constant(std::numeric_limits<S>::quiet_NaN()); }

  void validate() const {
    detail::require(all_finite(lower) && all_finite(upper) && (lower.array() < upper.array()).all(),
                    "JointLimits: position limits must be finite with lower < upper [rad]");
    detail::require(all_finite(max_velocity) && (max_velocity.array() > S(0)).all(),
                    "JointLimits: max_velocity must be finite and > 0 [rad/s]");
    detail::require(all_finite(max_acceleration) && (max_acceleration.array() > S(0)).all(),
                    "JointLimits: max_acceleration must be finite and > 0 [rad/s²]");
  }

  /// The fastest speed v [rad/s] from which braking at `a` in steps of `dt` (v, v − a dt,
  /// …, 0, each held for dt) covers at most `distance`. With c = a dt² and n = ⌊v/(a dt)⌋
  /// that distance is dt (n + 1) v − c n (n + 1)/2, piecewise linear in v, so
  /// n = ⌊(√(1 + 8 d/c) − 1)/2⌋ and v = (d + c n (n + 1)/2) / (dt (n + 1)). It is the exact
  /// discrete form of √(2 a d), which overshoots: issue 15's property test found a joint then
  /// stopped at its limit faster than `a` allows. Following it never needs more than a·dt.
  static S braking_speed(S a, S distance, S dt) noexcept {
    const S c = a * dt * dt;
    if (!(distance > S(0)) || !(c > S(0))) return S(0);
    const S n = std::floor((std::sqrt(S(1) + S(8) * distance / c) - S(1)) / S(2));
    return (distance + c * n * (n + S(1)) / S(2)) / (dt * (n + S(1)));
  }

  /// True when q is within [lower, upper] for every joint.
  bool within(const Joints& q) const noexcept {
    return all_finite(q) && (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
  }

  /// The velocity to send, from the commanded `qdot`, the measured position `q` and the last
  /// sent velocity `previous`, over the period `dt` [s]. Returns ok, saturated (any limit
  /// acted), or non_finite_input (a NaN/inf command or state: the joints brake toward zero
  /// within the acceleration limit). The output is always finite and within max_velocity.
  Status limit(const Joints& q, const Joints& qdot, const Joints& previous, S dt,
               Joints& out) const noexcept {
    Status st = Status::ok;
    Joints prev = previous;
    if (!all_finite(prev)) {
      prev.setZero();
      st = Status::non_finite_input;
    }
    prev = prev.cwiseMax(-max_velocity).cwiseMin(max_velocity);
    if (!(is_finite(dt) && dt > S(0))) {
      out.setZero();  // no time step: nothing can be integrated safely
      return Status::invalid_argument;
    }
    Joints want = qdot;
    const bool state_ok = all_finite(q);
    if (!all_finite(want) || !state_ok) {
      want.setZero();  // safe stop
      st = Status::non_finite_input;
    }
    // Velocity: one factor for all joints keeps the direction in joint space.
    S k = S(1);
    for (int i = 0; i < N; ++i)
      if (std::abs(want(i)) > max_velocity(i)) k = std::min(k, max_velocity(i) / std::abs(want(i)));
    if (k < S(1)) {
      want *= k;
      if (st == Status::ok) st = Status::saturated;
    }
    // Position: braking curve toward each limit.
    if (state_ok) {
      for (int i = 0; i < N; ++i) {
        const S to_upper = std::max(S(0), upper(i) - q(i));
        const S to_lower = std::max(S(0), q(i) - lower(i));
        const S cap_up = std::min(braking_speed(max_acceleration(i), to_upper, dt), to_upper / dt);
        const S cap_down = std::min(braking_speed(max_acceleration(i), to_lower, dt), to_lower / dt);
        if (want(i) > cap_up) {
          want(i) = cap_up;
          if (st == Status::ok) st = Status::saturated;
        } else if (want(i) < -cap_down) {
          want(i) = -cap_down;
          if (st == Status::ok) st = Status::saturated;
        }
      }
    }
    // Acceleration: per joint, the change is bounded by a_max dt.
    for (int i = 0; i < N; ++i) {
      const S dmax = max_acceleration(i) * dt;
      const S d = want(i) - prev(i);
      if (std::abs(d) > dmax) {
        want(i) = prev(i) + (d > S(0) ? dmax : -dmax);
        if (st == Status::ok) st = Status::saturated;
      }
    }
    // Last guard: never step past a position limit, never exceed the velocity limit.
    if (state_ok) {
      for (int i = 0; i < N; ++i) {
        const S hi = (upper(i) - q(i)) / dt, lo = (lower(i) - q(i)) / dt;
        want(i) = std::min(std::max(want(i), std::min(lo, S(0))), std::max(hi, S(0)));
      }
    }
    out = want.cwiseMax(-max_velocity).cwiseMin(max_velocity);
    if (!all_finite(out)) {  // unreachable for finite limits; kept as the final guarantee
      out.setZero();
      st = Status::non_finite_input;
    }
    return st;
  }
};

/// Slow-down and halt by the condition number κ of the task Jacobian, with hysteresis (as
/// MoveIt Servo does): scale 1 below `slow_down`, falling linearly to 0 at `halt`; once halted,
/// motion resumes only when κ drops below `resume` (< halt).
template <class S>
class ConditionGuard {
 public:
  ConditionGuard(S slow_down = S(1e3), S halt = S(1e4), S resume = S(5e3))
      : slow_(slow_down), halt_(halt), resume_(resume) {
    detail::require(is_finite(slow_down) && slow_down >= S(1) && slow_down < halt && is_finite(halt),
                    "ConditionGuard: need 1 <= slow_down < halt, finite");
    detail::require(resume <= halt && resume > S(0),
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
                          : !valid ? Status::invalid_argument : Status::degenerate;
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
    detail::require(is_finite(timeout) && timeout > S(0), "Watchdog: timeout must be finite and > 0 [s]");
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
