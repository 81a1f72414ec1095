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

  /// Saturates `v` in place; returns ok, saturated (scaled), or non_finite_input (zeroed).
  Status saturate(Twist<S>& v) const noexcept {
    if (!all_finite(v)) {
      v.setZero();
      return Status::non_finite_input;
    }
    S k = S(1);
    const S nl = v.template head<3>().norm(), na = v.template tail<3>().norm();
    if (nl > max_linear) k = std::min(k, max_linear / nl);
    if (na > max_angular) k = std::min(k, max_angular / na);
    for (int i = 0; i < 6; ++i)
      if (std::abs(v(i)) > max_axis(i)) k = std::min(k, max_axis(i) / std::abs(v(i)));
    if (k < S(1)) {
      v *= k;
      return Status::saturated;
    }
    return Status::ok;
  }

  /// Saturates `v` and limits its change from `previous` over `dt` [s]; a non-finite command
  /// becomes a stop that still respects the acceleration limit. Returns ok, saturated, or
  /// non_finite_input.
  Status limit(Twist<S>& v, const Twist<S>& previous, S dt) const noexcept {
    Status st = saturate(v);
    if (!all_finite(previous) || !(is_finite(dt) && dt > S(0))) return st;
    const Twist<S> d = v - previous;
    S k = S(1);
    const S dl = d.template head<3>().norm(), da = d.template tail<3>().norm();
    if (dl > max_linear_acceleration * dt) k = std::min(k, max_linear_acceleration * dt / dl);
    if (da > max_angular_acceleration * dt) k = std::min(k, max_angular_acceleration * dt / da);
    if (k < S(1)) {
      v = previous + k * d;
      if (st == Status::ok) st = Status::saturated;
    }
    return st;
  }
};

/// Joint velocity, acceleration and position limits for N joints [rad, rad/s, rad/s²].
/// Toward a position limit a joint may move at most at sqrt(2 a d) (a braking curve that
/// stops it at the limit with its acceleration a, d the distance left) and never farther
/// than the limit in one step; away from it, freely.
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
        const S cap_up = std::min(std::sqrt(S(2) * max_acceleration(i) * to_upper), to_upper / dt);
        const S cap_down = std::min(std::sqrt(S(2) * max_acceleration(i) * to_lower), to_lower / dt);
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

  /// The factor to multiply the command by for condition number `kappa` (inf or NaN halts).
  /// `status` (optional) gets ok, saturated (slowing down) or degenerate (halted).
  S scale(S kappa, Status* status = nullptr) noexcept {
    Status st = Status::ok;
    S k = S(1);
    if (!is_finite(kappa) || kappa >= halt_) halted_ = true;
    if (halted_ && is_finite(kappa) && kappa < resume_) halted_ = false;
    if (halted_) {
      k = S(0);
      st = Status::degenerate;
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

/// Fires when no fresh input came within `timeout` [s].
template <class S>
class Watchdog {
 public:
  explicit Watchdog(S timeout) : timeout_(timeout) {
    detail::require(is_finite(timeout) && timeout > S(0), "Watchdog: timeout must be finite and > 0 [s]");
  }
  void kick(S t) noexcept {
    if (is_finite(t)) {
      last_ = t;
      armed_ = true;
    }
  }
  /// True when never kicked, or last kicked more than `timeout` before `t`.
  bool expired(S t) const noexcept { return !armed_ || !is_finite(t) || t - last_ > timeout_; }
  S age(S t) const noexcept { return armed_ ? t - last_ : std::numeric_limits<S>::infinity(); }

 private:
  S timeout_;
  S last_ = S(0);
  bool armed_ = false;
};

}  // namespace parallax::control
