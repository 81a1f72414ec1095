/// @file
/// Joint velocity, acceleration and position limits of a robot with N joints: braking toward a
/// position limit, stopping at it, never non-finite. `noexcept` and allocation-free after
/// construction. (In 0.1: `control::JointLimits` in control/limits.hpp, still an alias.)
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "parallax/core/types.hpp"
#include "parallax/detail/require.hpp"

namespace parallax::robot {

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
  static Joints nan_joints() noexcept {
    return Joints::Constant(std::numeric_limits<S>::quiet_NaN());
  }

  void validate() const {
    parallax::detail::require(
        "parallax::robot::",
        all_finite(lower) && all_finite(upper) && (lower.array() < upper.array()).all(),
        "JointLimits: position limits must be finite with lower < upper [rad]");
    parallax::detail::require(
        "parallax::robot::", all_finite(max_velocity) && (max_velocity.array() > S(0)).all(),
        "JointLimits: max_velocity must be finite and > 0 [rad/s]");
    parallax::detail::require(
        "parallax::robot::",
        all_finite(max_acceleration) && (max_acceleration.array() > S(0)).all(),
        "JointLimits: max_acceleration must be finite and > 0 [rad/s²]");
  }

  /// The fastest speed v [rad/s] from which braking at `a` in steps of `dt` (v, v − a dt,
  /// …, 0, each held for dt) covers at most `distance`. With c = a dt² and n = ⌊v/(a dt)⌋
  /// that distance is dt (n + 1) v − c n (n + 1)/2, piecewise linear in v, so
  /// n = ⌊(√(1 + 8 d/c) − 1)/2⌋ and v = (d + c n (n + 1)/2) / (dt (n + 1)). It is the exact
  /// discrete form of √(2 a d), which overshoots: a property test found a joint then
  /// stopped at its limit faster than `a` allows. Following it never needs more than a·dt.
  static S braking_speed(S a, S distance, S dt) noexcept {
    const S c = a * dt * dt;
    if (!(distance > S(0)) || !(c > S(0))) return S(0);
    const S n = std::floor((std::sqrt(S(1) + S(8) * distance / c) - S(1)) / S(2));
    return (distance + c * n * (n + S(1)) / S(2)) / (dt * (n + S(1)));
  }

  /// True when q is within [lower, upper] for every joint.
  bool within(const Joints& q) const noexcept {
    return all_finite(q) && (q.array() >= lower.array()).all() &&
           (q.array() <= upper.array()).all();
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
        const S cap_down =
            std::min(braking_speed(max_acceleration(i), to_lower, dt), to_lower / dt);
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

}  // namespace parallax::robot

namespace parallax::control {
/// 0.1's spelling.
template <class S, int N>
using JointLimits
    [[deprecated("parallax::control::JointLimits is now parallax::robot::JointLimits")]] =
        robot::JointLimits<S, N>;
}  // namespace parallax::control
