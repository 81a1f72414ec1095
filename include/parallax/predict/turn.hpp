/// @file
/// The coordinated turn with an unknown turn rate in Cartesian velocity, state
/// [x, y, ẋ, ẏ, ω], and its straight-line special case over the same state: the pair an
/// interacting multiple model needs to mix a constant-velocity and a turning target
/// (`ImmFilter<CartesianTurn<S>>`, `turning_pair`). Bar-Shalom, Li and Kirubarajan,
/// "Estimation with Applications to Tracking and Navigation" (2001), §11.7.2; the IMM of a CV
/// and a CT model of one state as in its §11.7.3. Not in the thesis: its coordinated turn
/// (`CoordinatedTurn`, eqs 3.21–3.25) holds heading and speed, whose angle cannot be mixed
/// with a constant-velocity model's velocity.
#pragma once

#include <cmath>

#include "parallax/predict/imm.hpp"

namespace parallax::predict {

/// The turn of a point with velocity (ẋ, ẏ) at rate ω [rad/s] over ΔT:
///   x' = x + (sin ωΔT / ω) ẋ − ((1 − cos ωΔT) / ω) ẏ,  ẋ' = cos ωΔT ẋ − sin ωΔT ẏ,
///   y' = y + ((1 − cos ωΔT) / ω) ẋ + (sin ωΔT / ω) ẏ,  ẏ' = sin ωΔT ẋ + cos ωΔT ẏ,  ω' = ω;
/// at ω = 0 the straight line (the limits, taken by their series below |ωΔT| = 10⁻³).
/// With `turns` false the motion is the straight line and ω' = 0 (the constant-velocity
/// member of a pair). Written once for any scalar so that the tests can differentiate it.
template <class T>
Eigen::Matrix<T, 5, 1> cartesian_turn(const Eigen::Matrix<T, 5, 1>& s, T dt, bool turns) {
  using std::abs;
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 5, 1> out = s;
  if (!turns) {
    out(0) = s(0) + s(2) * dt;
    out(1) = s(1) + s(3) * dt;
    out(4) = T(0);
    return out;
  }
  const T w = s(4), wt = w * dt;
  T a, b;  // sin(ωΔT)/ω and (1 − cos ωΔT)/ω
  if (abs(wt) < T(1e-3)) {
    a = dt * (T(1) - wt * wt / T(6));
    b = dt * wt * (T(0.5) - wt * wt / T(24));
  } else {
    a = sin(wt) / w;
    b = (T(1) - cos(wt)) / w;
  }
  const T c = cos(wt), sn = sin(wt);
  out(0) = s(0) + a * s(2) - b * s(3);
  out(1) = s(1) + b * s(2) + a * s(3);
  out(2) = c * s(2) - sn * s(3);
  out(3) = sn * s(2) + c * s(3);
  return out;
}

/// The coordinated turn of an image point in Cartesian velocity (`turns` true), or the
/// straight line over the same state (`turns` false, ω held at 0). Process noise: white
/// acceleration σ_a [units/s²] on each axis, Γ = (ΔT²/2, ΔT) as `ConstantVelocity`'s full
/// form, and for the turn a white turn-rate acceleration σ_α [rad/s²], Q_ωω = σ_α² ΔT²; the
/// straight model's Q_ωω is the same, so that a mixed estimate keeps a turn-rate variance.
template <class S>
struct CartesianTurn : detail::LinearPointState<S, 5> {
  using Scalar = S;
  static constexpr int kStateDim = 5;
  static constexpr bool kLinear = false;
  using State = Eigen::Matrix<S, 5, 1>;
  using Covariance = Eigen::Matrix<S, 5, 5>;

  /// @param acceleration σ_a [units/s²]; @param turn_acceleration σ_α [rad/s²];
  /// @param turning false for the straight-line member of a pair
  explicit CartesianTurn(S acceleration = S(1), S turn_acceleration = S(1), bool turning = true)
      : a(acceleration), alpha(turn_acceleration), turns(turning) {
    detail::require_positive(a, "CartesianTurn: acceleration");
    detail::require_positive(alpha, "CartesianTurn: turn_acceleration");
  }
  S a, alpha;
  bool turns;

  State propagate(const State& x, S dt) const noexcept { return cartesian_turn<S>(x, dt, turns); }

  /// ∂f/∂x, exact (the ω column by the series below |ωΔT| = 10⁻³, as the motion).
  Covariance jacobian(const State& x, S dt) const noexcept {
    Covariance f = Covariance::Identity();
    if (!turns) {
      f(0, 2) = f(1, 3) = dt;
      f(4, 4) = S(0);
      return f;
    }
    const S w = x(4), wt = w * dt, vx = x(2), vy = x(3);
    const S c = std::cos(wt), sn = std::sin(wt);
    S a, b, da, db;  // sin(ωΔT)/ω, (1 − cos ωΔT)/ω and their ω-derivatives
    if (std::abs(wt) < S(1e-3)) {
      a = dt * (S(1) - wt * wt / S(6));
      b = dt * wt * (S(0.5) - wt * wt / S(24));
      da = -dt * dt * wt / S(3);
      db = dt * dt * (S(0.5) - wt * wt / S(8));
    } else {
      a = sn / w;
      b = (S(1) - c) / w;
      da = (dt * c - a) / w;
      db = (dt * sn - b) / w;
    }
    f(0, 2) = a;
    f(0, 3) = -b;
    f(1, 2) = b;
    f(1, 3) = a;
    f(2, 2) = c;
    f(2, 3) = -sn;
    f(3, 2) = sn;
    f(3, 3) = c;
    f(0, 4) = da * vx - db * vy;
    f(1, 4) = db * vx + da * vy;
    f(2, 4) = -dt * (sn * vx + c * vy);
    f(3, 4) = dt * (c * vx - sn * vy);
    return f;
  }

  Covariance process_noise(const State&, S dt) const noexcept {
    const S a2 = a * a, dt2 = dt * dt;
    Covariance q = Covariance::Zero();
    q(0, 0) = q(1, 1) = a2 * dt2 * dt2 / S(4);
    q(2, 2) = q(3, 3) = a2 * dt2;
    q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = a2 * dt2 * dt / S(2);
    q(4, 4) = alpha * alpha * dt2;
    return q;
  }

  /// Two-point start: position and velocity as measured, ω = 0 with variance `prior`.
  static void from_position_velocity(const Vec2<S>& z, const Vec2<S>& v,
                                     const Eigen::Matrix<S, 4, 4>& c, S prior, State& x,
                                     Covariance& p) noexcept {
    x(0) = z(0);
    x(1) = z(1);
    x(2) = v(0);
    x(3) = v(1);
    x(4) = S(0);
    p = Covariance::Zero();
    p.template topLeftCorner<4, 4>() = c;
    p(4, 4) = prior;
  }
};

/// A straight-line and a turning model of white-acceleration σ `acceleration` [units/s²],
/// the turn rate's acceleration σ `turn_acceleration` [rad/s²]: the pair of an IMM that
/// follows both a target that keeps its velocity and one that circles. A circle lasts as long
/// as a straight run, so both mean sojourns are 2 s (`ModelPair`'s default second sojourn,
/// 0.3 s, is a manoeuvre's).
template <class S>
ModelPair<CartesianTurn<S>> turning_pair(S acceleration, S turn_acceleration) {
  ModelPair<CartesianTurn<S>> m;
  m.first = CartesianTurn<S>(acceleration, turn_acceleration, false);
  m.second = CartesianTurn<S>(acceleration, turn_acceleration, true);
  m.first_sojourn = S(2);
  m.second_sojourn = S(2);
  return m;
}

}  // namespace parallax::predict
