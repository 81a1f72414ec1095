/// @file
/// The linear Kalman filter of an image point (thesis §3.1.2, eqs 3.5–3.17) and its linear
/// motion models: constant velocity (eqs 3.1–3.11, state [x, y, ẋ, ẏ]) and constant
/// acceleration (state [x, y, ẋ, ẏ, ẍ, ÿ]). Process noise in the thesis's diagonal form
/// (eq 3.13) or the full discrete white-noise form (erratum 11).
#pragma once

#include <sstream>
#include <stdexcept>

#include "parallax/predict/filter.hpp"

namespace parallax::predict {

/// Which discrete process-noise covariance a linear model uses.
enum class NoiseForm {
  diagonal,  ///< the thesis's eq 3.13: only the diagonal of the white-acceleration covariance
  full,      ///< the full discrete white-noise covariance, with the position–velocity terms
};

namespace detail {
template <class S>
void require_positive(S v, const char* what) {
  if (!(is_finite(v) && v > S(0))) {
    std::ostringstream m;
    m << "parallax::predict::" << what << " must be finite and > 0, got " << v;
    throw std::invalid_argument(m.str());
  }
}
/// What the linear image-point models share: the state starts [x, y, ẋ, ẏ, …], nothing wraps.
template <class S, int N>
struct LinearPointState {
  using State = Eigen::Matrix<S, N, 1>;
  using Covariance = Eigen::Matrix<S, N, N>;
  static Vec2<S> position(const State& x) noexcept { return x.template head<2>(); }
  static Vec2<S> velocity(const State& x) noexcept { return x.template segment<2>(2); }
  static void add_position(State& x, const Vec2<S>& d) noexcept { x.template head<2>() += d; }
  static void normalize(State&) noexcept {}
  static State difference(const State& a, const State& b) noexcept { return a - b; }
  static void bound_covariance(Covariance&) noexcept {}
};
}  // namespace detail

/// Constant velocity of an image point: x_k = x_{k−1} + ẋ ΔT (eqs 3.1–3.4 with zero
/// acceleration), the acceleration a being the process noise. Eq 3.13 (diagonal):
/// Q = a² diag(ΔT⁴/4, ΔT⁴/4, ΔT², ΔT²); full (erratum 11): per axis
/// a² [[ΔT⁴/4, ΔT³/2], [ΔT³/2, ΔT²]].
template <class S>
struct ConstantVelocity : detail::LinearPointState<S, 4> {
  using Scalar = S;
  static constexpr int kStateDim = 4;
  static constexpr bool kLinear = true;
  using State = Eigen::Matrix<S, 4, 1>;
  using Covariance = Eigen::Matrix<S, 4, 4>;

  /// @param acceleration a, the σ of the unmodelled acceleration [units/s²] (thesis a = 0.1)
  explicit ConstantVelocity(S acceleration = S(0.1), NoiseForm form = NoiseForm::full)
      : a(acceleration), noise(form) {
    detail::require_positive(a, "ConstantVelocity: acceleration");
  }
  S a;
  NoiseForm noise;

  Covariance jacobian(const State&, S dt) const noexcept {  // Φ of eq 3.9
    Covariance f = Covariance::Identity();
    f(0, 2) = dt;
    f(1, 3) = dt;
    return f;
  }
  State propagate(const State& x, S dt) const noexcept { return jacobian(x, dt) * x; }
  Covariance process_noise(const State&, S dt) const noexcept {
    const S a2 = a * a, dt2 = dt * dt;
    Covariance q = Covariance::Zero();
    q(0, 0) = q(1, 1) = a2 * dt2 * dt2 / S(4);
    q(2, 2) = q(3, 3) = a2 * dt2;
    if (noise == NoiseForm::full) q(0, 2) = q(2, 0) = q(1, 3) = q(3, 1) = a2 * dt2 * dt / S(2);
    return q;
  }
  static void from_position_velocity(const Vec2<S>& z, const Vec2<S>& v,
                                     const Eigen::Matrix<S, 4, 4>& c, S, State& x,
                                     Covariance& p) noexcept {
    // Coefficient writes: the comma initializer's packet load of a Vec2<float> trips g++ 12's
    // -Warray-bounds once inlined into Filter::update (a false positive).
    x(0) = z(0);
    x(1) = z(1);
    x(2) = v(0);
    x(3) = v(1);
    p = c;
  }
};

/// Constant acceleration of an image point (eqs 3.1–3.4 with the acceleration as a state),
/// the jerk j being the process noise. Diagonal or full discrete white-jerk covariance:
/// Q = j² Γ Γᵀ per axis with Γ = (ΔT³/6, ΔT²/2, ΔT).
template <class S>
struct ConstantAcceleration : detail::LinearPointState<S, 6> {
  using Scalar = S;
  static constexpr int kStateDim = 6;
  static constexpr bool kLinear = true;
  using State = Eigen::Matrix<S, 6, 1>;
  using Covariance = Eigen::Matrix<S, 6, 6>;

  /// @param jerk j, the σ of the unmodelled jerk [units/s³]
  explicit ConstantAcceleration(S jerk = S(1), NoiseForm form = NoiseForm::full)
      : j(jerk), noise(form) {
    detail::require_positive(j, "ConstantAcceleration: jerk");
  }
  S j;
  NoiseForm noise;

  Covariance jacobian(const State&, S dt) const noexcept {
    Covariance f = Covariance::Identity();
    for (int i = 0; i < 2; ++i) {
      f(i, 2 + i) = dt;
      f(i, 4 + i) = dt * dt / S(2);
      f(2 + i, 4 + i) = dt;
    }
    return f;
  }
  State propagate(const State& x, S dt) const noexcept { return jacobian(x, dt) * x; }
  Covariance process_noise(const State&, S dt) const noexcept {
    const Eigen::Matrix<S, 3, 1> g(dt * dt * dt / S(6), dt * dt / S(2), dt);
    Eigen::Matrix<S, 3, 3> axis = j * j * g * g.transpose();
    if (noise == NoiseForm::diagonal) axis = Eigen::Matrix<S, 3, 3>(axis.diagonal().asDiagonal());
    Covariance q = Covariance::Zero();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) q(2 * r, 2 * c) = q(2 * r + 1, 2 * c + 1) = axis(r, c);
    return q;
  }
  static void from_position_velocity(const Vec2<S>& z, const Vec2<S>& v,
                                     const Eigen::Matrix<S, 4, 4>& c, S prior, State& x,
                                     Covariance& p) noexcept {
    x << z, v, Vec2<S>::Zero();
    p = Covariance::Identity() * prior;
    p.template topLeftCorner<4, 4>() = c;
  }
};

/// The linear Kalman filter (eqs 3.12–3.17) with a Joseph-form covariance update (the update
/// is `GaussianFilter`'s): x⁻ = F x (eq 3.9), P⁻ = F P Fᵀ + Q (eq 3.12).
template <class Model>
class KalmanFilter : public GaussianFilter<KalmanFilter<Model>, Model> {
  using Base = GaussianFilter<KalmanFilter<Model>, Model>;

 public:
  using typename Base::Covariance;
  using typename Base::S;
  using typename Base::State;
  static_assert(Model::kLinear,
                "parallax::predict::KalmanFilter needs a linear model; use the EKF or UKF");
  explicit KalmanFilter(const Model& model = Model(),
                        const FilterConfig<S>& config = FilterConfig<S>())
      : Base(model, config) {}

  bool propagate(S dt, const State& x0, const Covariance& p0, State& x,
                 Covariance& p) const noexcept {
    const Covariance f = this->model().jacobian(x0, dt);
    x = f * x0;  // linear model: f(x) = F x (eq 3.9)
    p = f * p0 * f.transpose();
    p += this->model().process_noise(x0, dt);  // eq 3.12
    return true;
  }
};

/// The thesis's tuning (§4.2.2, eqs 4.6–4.8), in pixels: a = 0.1, R = 25 I, P0 = 100 I.
template <class S>
FilterConfig<S> thesis_config() {
  FilterConfig<S> c;
  c.measurement_sigma = S(5);
  c.initial_variance = S(100);
  return c;
}

}  // namespace parallax::predict
