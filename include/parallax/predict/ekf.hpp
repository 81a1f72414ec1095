/// @file
/// The extended Kalman filter of an image point (thesis §3.2, eqs 3.21–3.42) and the
/// coordinated-turn image-plane model with its exact Jacobian (erratum 12).
#pragma once

#include <algorithm>
#include <cmath>

#include "parallax/predict/kalman.hpp"

namespace parallax::predict {

/// The coordinated-turn motion (eqs 3.21–3.25), written once for any scalar type so that the
/// tests can differentiate it with Eigen's AutoDiff. State [x, y, θ, u, ω]: image position,
/// heading θ [rad] from the x axis, speed u [units/s], turn rate ω [rad/s]:
///   x' = x + u ΔT cos(θ + ω ΔT/2),  y' = y + u ΔT sin(θ + ω ΔT/2),  θ' = θ + ω ΔT.
template <class T>
Eigen::Matrix<T, 5, 1> coordinated_turn(const Eigen::Matrix<T, 5, 1>& s, T dt) {
  using std::cos;
  using std::sin;
  const T phi = s(2) + s(4) * dt * T(0.5);
  Eigen::Matrix<T, 5, 1> out = s;
  out(0) = s(0) + s(3) * dt * cos(phi);
  out(1) = s(1) + s(3) * dt * sin(phi);
  out(2) = s(2) + s(4) * dt;
  return out;
}

/// The coordinated-turn model. Process noise: white linear acceleration (σ_a [units/s²]) along
/// the heading and white angular acceleration (σ_α [rad/s²]), discretized as
/// Q = Γ diag(σ_a², σ_α²) Γᵀ with Γ = [[ΔT²/2 cos φ, 0], [ΔT²/2 sin φ, 0], [0, ΔT²/2],
/// [ΔT, 0], [0, ΔT]], φ = θ + ωΔT/2. (The thesis adds noise of "5 pixel/sec and 10 deg/sec" to u
/// and ω; the defaults read those as rates per second.)
template <class S>
struct CoordinatedTurn {
  using Scalar = S;
  static constexpr int kStateDim = 5;
  static constexpr bool kLinear = false;
  using State = Eigen::Matrix<S, 5, 1>;
  using Covariance = Eigen::Matrix<S, 5, 5>;
  static constexpr S kPi = S(3.14159265358979323846);

  /// @param linear_acceleration σ_a [units/s²]; @param angular_acceleration σ_α [rad/s²]
  explicit CoordinatedTurn(S linear_acceleration = S(5),
                           S angular_acceleration = S(10 * 3.14159265358979323846 / 180))
      : sigma_a(linear_acceleration), sigma_alpha(angular_acceleration) {
    detail::require_positive(sigma_a, "CoordinatedTurn: linear_acceleration");
    detail::require_positive(sigma_alpha, "CoordinatedTurn: angular_acceleration");
  }
  S sigma_a, sigma_alpha;

  State propagate(const State& x, S dt) const noexcept { return coordinated_turn<S>(x, dt); }

  /// The exact ∂f/∂x of eqs 3.21–3.25, evaluated at φ = θ + ωΔT/2 — the angle the model uses;
  /// eq 3.34 evaluates it at θ and eq 3.36 repeats a row (erratum 12). Finite at u = 0, where
  /// the heading column vanishes (the heading is then unobservable).
  Covariance jacobian(const State& x, S dt) const noexcept {
    const S phi = x(2) + x(4) * dt / S(2);
    const S c = std::cos(phi), s = std::sin(phi), u = x(3);
    Covariance f = Covariance::Identity();
    f(0, 2) = -u * dt * s;
    f(0, 3) = dt * c;
    f(0, 4) = -u * dt * dt / S(2) * s;
    f(1, 2) = u * dt * c;
    f(1, 3) = dt * s;
    f(1, 4) = u * dt * dt / S(2) * c;
    f(2, 4) = dt;
    return f;
  }

  Covariance process_noise(const State& x, S dt) const noexcept {
    const S phi = x(2) + x(4) * dt / S(2);
    Eigen::Matrix<S, 5, 2> g = Eigen::Matrix<S, 5, 2>::Zero();
    g(0, 0) = dt * dt / S(2) * std::cos(phi);
    g(1, 0) = dt * dt / S(2) * std::sin(phi);
    g(3, 0) = dt;
    g(2, 1) = dt * dt / S(2);
    g(4, 1) = dt;
    const Vec2<S> var(sigma_a * sigma_a, sigma_alpha * sigma_alpha);
    return g * var.asDiagonal() * g.transpose();
  }

  static Vec2<S> position(const State& x) noexcept { return x.template head<2>(); }
  static Vec2<S> velocity(const State& x) noexcept {
    return Vec2<S>(x(3) * std::cos(x(2)), x(3) * std::sin(x(2)));
  }
  static void add_position(State& x, const Vec2<S>& d) noexcept { x.template head<2>() += d; }
  /// Heading wrapped into (−π, π].
  static S wrap(S a) noexcept {
    if (!is_finite(a)) return a;
    a = std::remainder(a, S(2) * kPi);
    return a <= -kPi ? a + S(2) * kPi : a;
  }
  static void normalize(State& x) noexcept { x(2) = wrap(x(2)); }
  static State difference(const State& a, const State& b) noexcept {
    State d = a - b;
    d(2) = wrap(d(2));
    return d;
  }
  /// While u ≈ 0 the heading is unobservable and its variance would grow without bound; it is
  /// capped at π² by a congruence scaling of its row and column, which keeps P PSD.
  static void bound_covariance(Covariance& p) noexcept {
    const S cap = kPi * kPi;
    if (p(2, 2) > cap) {
      const S d = std::sqrt(cap / p(2, 2));
      p.row(2) *= d;
      p.col(2) *= d;
    }
  }
  /// Two-point start: θ = atan2(v_y, v_x), u = |v|, ω = 0; the covariance of (θ, u) is the
  /// first-order image of the velocity's, and θ gets variance π² when |v| is within noise.
  static void from_position_velocity(const Vec2<S>& z, const Vec2<S>& v,
                                     const Eigen::Matrix<S, 4, 4>& c, S prior, State& x,
                                     Covariance& p) noexcept {
    const S speed2 = v.squaredNorm();
    const S speed = std::sqrt(speed2);
    x << z, std::atan2(v.y(), v.x()), speed, S(0);
    Eigen::Matrix<S, 4, 4> j = Eigen::Matrix<S, 4, 4>::Zero();  // ∂(x, y, θ, u)/∂(z, v)
    j(0, 0) = j(1, 1) = S(1);
    const S noise2 = c.template bottomRightCorner<2, 2>().trace();
    const bool heading_known = speed2 > noise2;  // speed above ~1σ of the velocity noise
    if (heading_known) {
      j(2, 2) = -v.y() / speed2;
      j(2, 3) = v.x() / speed2;
      j(3, 2) = v.x() / speed;
      j(3, 3) = v.y() / speed;
    } else if (speed > S(0)) {
      j(3, 2) = v.x() / speed;
      j(3, 3) = v.y() / speed;
    }
    p = Covariance::Zero();
    p.template topLeftCorner<4, 4>() = j * c * j.transpose();
    if (!heading_known) {
      p(2, 2) = kPi * kPi;
      p(3, 3) = std::max(p(3, 3), noise2);
    }
    p(4, 4) = prior;
  }
};

/// The extended Kalman filter (eqs 3.38–3.42) with the exact Jacobian and a Joseph-form
/// update.
/// x⁻ = f(x) (eqs 3.21–3.25), P⁻ = F P Fᵀ + Q with F = ∂f/∂x at x (eq 3.39).
template <class Model>
class ExtendedKalmanFilter : public GaussianFilter<ExtendedKalmanFilter<Model>, Model> {
  using Base = GaussianFilter<ExtendedKalmanFilter<Model>, Model>;

 public:
  using typename Base::Covariance;
  using typename Base::S;
  using typename Base::State;
  explicit ExtendedKalmanFilter(const Model& model = Model(),
                                const FilterConfig<S>& config = FilterConfig<S>())
      : Base(model, config) {}

  bool propagate(S dt, const State& x0, const Covariance& p0, State& x,
                 Covariance& p) const noexcept {
    const Covariance f = this->model().jacobian(x0, dt);
    x = this->model().propagate(x0, dt);
    p = f * p0 * f.transpose();
    p += this->model().process_noise(x0, dt);  // eq 3.39
    return true;
  }
};

}  // namespace parallax::predict
