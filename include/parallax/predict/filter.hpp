/// @file
/// The bookkeeping shared by every image-point filter (thesis Chapter 3): variable dt, a known
/// ego-motion input, the two-point start, Joseph-form updates of the image position, innovation
/// gating, divergence detection and coasting — one implementation, in the CRTP base
/// `GaussianFilter`. Each algorithm is one class in its own header that supplies only its
/// propagation of mean and covariance: `KalmanFilter` (kalman.hpp, eqs 3.12–3.17),
/// `RecursiveLeastSquares` (rls.hpp, eqs 3.18–3.20 corrected, erratum 10),
/// `ExtendedKalmanFilter` (ekf.hpp, eqs 3.38–3.42) and `UnscentedKalmanFilter` (ukf.hpp).
/// docs/extending.md shows how to add one.
///
/// A model type `M` provides (all `noexcept`, fixed size):
///   `Scalar`, `kStateDim`, `kLinear`; `State`, `Covariance` typedefs;
///   `State propagate(const State&, S dt) const` — the motion f(x, dt) without the input;
///   `Covariance jacobian(const State&, S dt) const` — ∂f/∂x;
///   `Covariance process_noise(const State&, S dt) const` — Q;
///   `Vec2 position(const State&)`, `Vec2 velocity(const State&)` — the image point and the
///   target's own image velocity; `void add_position(State&, const Vec2&)` — applies the
///   ego-motion displacement; `void normalize(State&)` — e.g. angle wrapping;
///   `State difference(const State& a, const State& b)` — a − b with angles wrapped;
///   `void from_position_velocity(z, v, C, prior, State& x, Covariance& P)` — a state from an
///   image position and velocity with joint 4 × 4 covariance C (the two-point start), the
///   other states at variance `prior`; `void bound_covariance(Covariance&)` — e.g. caps an
///   unobservable angle's variance.
/// The measurement is always the image position: h(x) = position(x), H = [I₂ 0].
#pragma once

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "parallax/core/types.hpp"
#include "parallax/detail/small_matrix.hpp"

namespace parallax::predict {

/// χ² quantiles for 2 degrees of freedom (the innovation of an image point).
inline constexpr double kChi2Dof2_p95 = 5.991464547107979;
inline constexpr double kChi2Dof2_p99 = 9.210340371976184;
inline constexpr double kChi2Dof2_p999 = 13.815510557964274;
/// The two-sided 95 % band of a single 2-dof NIS sample: χ²₂(0.025), χ²₂(0.975).
inline constexpr double kChi2Dof2_p025 = 0.050635615968579795;
inline constexpr double kChi2Dof2_p975 = 7.377758908227871;

namespace detail {

/// The innovation of an image-point measurement under a prior of covariance `p` (H = [I₂ 0]):
/// S = H P Hᵀ + R, its closed-form inverse (no factorization, no blocking workspace) and
/// determinant, and the NIS νᵀ S⁻¹ ν computed without overflow — ν scaled by its largest
/// component m, NIS = m² · ν̂ᵀ S⁻¹ ν̂ — so that a jump so large that ν or the NIS overflows gives
/// +inf (an outlier, never a degenerate filter). False: S is not positive definite.
template <class S, int N>
bool innovation_statistics(const Vec2<S>& nu, const Eigen::Matrix<S, N, N>& p, const Mat2<S>& r,
                           Mat2<S>& s_inv, S& det, S& nis) noexcept {
  const Mat2<S> s = p.template topLeftCorner<2, 2>() + r;
  det = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
  if (!(s(0, 0) > S(0) && det > S(0))) return false;
  s_inv << s(1, 1) / det, -s(0, 1) / det, -s(1, 0) / det, s(0, 0) / det;
  if (!all_finite(s_inv)) return false;
  nis = std::numeric_limits<S>::infinity();
  const S m = std::max(std::abs(nu(0)), std::abs(nu(1)));
  if (is_finite(m)) {
    const Vec2<S> u = m > S(0) ? Vec2<S>(nu / m) : Vec2<S>::Zero();
    nis = (m * m) * u.dot(s_inv * u);
    if (!is_finite(nis)) nis = std::numeric_limits<S>::infinity();
  }
  return true;
}

/// The Kalman update of (x, P) by the innovation ν of an image point (H = [I₂ 0]):
/// K = P Hᵀ S⁻¹ (eq 3.14 / 3.41), x += K ν, and the Joseph form
/// P = (I − KH) P (I − KH)ᵀ + K R Kᵀ, symmetrized. The caller checks the result is finite.
template <class S, int N>
void joseph_update(const Vec2<S>& nu, const Mat2<S>& s_inv, const Mat2<S>& r,
                   Eigen::Matrix<S, N, 1>& x, Eigen::Matrix<S, N, N>& p) noexcept {
  using Covariance = Eigen::Matrix<S, N, N>;
  const Eigen::Matrix<S, N, 2> k = p.template leftCols<2>() * s_inv;
  x += k * nu;
  Covariance ikh = Covariance::Identity();
  ikh.template leftCols<2>() -= k;
  Covariance joseph = ikh * p * ikh.transpose() + k * r * k.transpose();
  p = (S(0.5) * (joseph + joseph.transpose())).eval();  // eval: joseph appears transposed
}

/// The two-point start's joint covariance of position z and velocity (z − z₀)/T for
/// measurements of covariance R: Var z = R, Cov(z, v) = R/T, Var v = 2R/T².
template <class S>
Eigen::Matrix<S, 4, 4> two_point_covariance(const Mat2<S>& r, S t) noexcept {
  Eigen::Matrix<S, 4, 4> c;
  c << r, r / t, r / t, S(2) * r / (t * t);
  return c;
}

}  // namespace detail

/// Settings shared by every filter. Units are those of the measurements (pixels in the
/// thesis's tuning, or normalized coordinates) and seconds.
template <class S>
struct FilterConfig {
  S measurement_sigma = S(5);        ///< σ of each image coordinate; R = σ² I (thesis R = 25 I)
  S initial_variance = S(100);       ///< P0 = this · I on the states a measurement does not set
  S gate = S(kChi2Dof2_p999);        ///< NIS above this is an outlier; +inf disables gating
  int max_consecutive_outliers = 5;  ///< this many rejections in a row re-initialize the filter
  S divergence_low = S(kChi2Dof2_p025);   ///< NIS band of a consistent filter …
  S divergence_high = S(kChi2Dof2_p975);  ///< … out of which for
  int divergence_steps = 10;              ///< this many consecutive updates sets `diverged()`
  /// `RecursiveLeastSquares`' forgetting factor λ_f ∈ (0, 1]; 1 is the thesis's eq 3.20.
  S forgetting = S(1);
  S max_dt = S(10);  ///< predict() rejects dt above this [s]
  /// predict() rejects 0 < dt below this [s] (invalid_argument): a velocity from two points
  /// closer in time than this is noise over a vanishing interval. A `FeatureBank`
  /// treats such a frame as simultaneous with the last one.
  S min_dt = S(1e-4);
  /// Largest variance [units²] of any state before the filter counts as lost: predict()
  /// without updates (coasting) stops there with stale_input, and the next update starts
  /// the filter again from its measurement (a re-initialization). Keeps P finite forever.
  S max_variance = S(1e12);
  /// `UnscentedKalmanFilter`'s sigma-point spread: α ∈ (0, 1], β ≥ 0 (2 is optimal for
  /// Gaussians), κ ≥ 0. (These four fields belong to two algorithms; they stay in the shared
  /// settings so that one `FilterConfig` configures every built-in filter.)
  S ukf_alpha = S(1), ukf_beta = S(2), ukf_kappa = S(0);

  /// Throws `std::invalid_argument` naming the first bad parameter and its range.
  void validate() const {
    auto fail = [](const char* what) {
      throw std::invalid_argument(std::string("parallax::predict::FilterConfig: ") + what);
    };
    if (!(is_finite(measurement_sigma) && measurement_sigma > S(0)))
      fail("measurement_sigma must be finite and > 0");
    if (!(is_finite(initial_variance) && initial_variance > S(0)))
      fail("initial_variance must be finite and > 0");
    if (!(gate > S(0))) fail("gate must be > 0 (or +inf to disable gating)");
    if (max_consecutive_outliers < 1) fail("max_consecutive_outliers must be >= 1");
    if (!(is_finite(divergence_low) && is_finite(divergence_high) && divergence_low >= S(0) &&
          divergence_low < divergence_high))
      fail("divergence band must satisfy 0 <= divergence_low < divergence_high, finite");
    if (divergence_steps < 1) fail("divergence_steps must be >= 1");
    if (!(is_finite(forgetting) && forgetting > S(0) && forgetting <= S(1)))
      fail("forgetting must be in (0, 1]");
    if (!(is_finite(max_dt) && max_dt > S(0))) fail("max_dt must be finite and > 0 [s]");
    if (!(is_finite(min_dt) && min_dt >= S(0) && min_dt < max_dt))
      fail("min_dt must be finite and in [0, max_dt) [s]");
    if (!(is_finite(max_variance) && max_variance > initial_variance &&
          max_variance > measurement_sigma * measurement_sigma))
      fail("max_variance must be finite and above initial_variance and measurement_sigma^2");
    if (!(is_finite(ukf_alpha) && ukf_alpha > S(0) && ukf_alpha <= S(1)))
      fail("ukf_alpha must be in (0, 1]");
    if (!(is_finite(ukf_beta) && ukf_beta >= S(0))) fail("ukf_beta must be finite and >= 0");
    if (!(is_finite(ukf_kappa) && ukf_kappa >= S(0))) fail("ukf_kappa must be finite and >= 0");
  }
};

namespace detail {

/// What an image-point filter counts about itself since its last reset, and the rules that
/// move the counts: the time and ego-motion displacement since the reset (for the two-point
/// start), coasting out, the NIS band (divergence), outliers in a row and re-initializations.
/// A base of `GaussianFilter` and `ImmFilter`.
template <class S>
class FilterHealth {
 public:
  /// Normalized innovation squared of the last update (0 before any).
  S nis() const noexcept { return last_nis_; }
  /// How many times gating re-initialized the filter since the last reset.
  int reinitializations() const noexcept { return reinitializations_; }
  /// True after predict() coasted past `max_variance`; the next update restarts the filter.
  bool coasted_out() const noexcept { return coasted_out_; }

 protected:
  void clear_counters() noexcept {
    coasted_out_ = false;
    since_reset_ = S(0);
    ego_since_reset_.setZero();
    last_nis_ = S(0);
    out_of_band_ = 0;
    consecutive_outliers_ = 0;
    reinitializations_ = 0;
  }
  /// Keeps an update's NIS and counts the updates in a row outside [divergence_low,
  /// divergence_high].
  void record_nis(S nis, const FilterConfig<S>& c) noexcept {
    last_nis_ = is_finite(nis) ? nis : std::numeric_limits<S>::max();
    if (nis < c.divergence_low || nis > c.divergence_high) {
      if (out_of_band_ < c.divergence_steps) ++out_of_band_;
    } else {
      out_of_band_ = 0;
    }
  }
  /// Whether predict(dt, ego) may step: dt outside [min_dt, max_dt] (with dt > 0) or
  /// non-finite is invalid_argument, a non-finite `ego` non_finite_input, a filter that
  /// coasted out stale_input; else ok.
  Status check_step(S dt, const Vec2<S>& ego, const FilterConfig<S>& c) const noexcept {
    if (!(is_finite(dt) && dt > S(0) && dt >= c.min_dt && dt <= c.max_dt))
      return Status::invalid_argument;
    if (!all_finite(ego)) return Status::non_finite_input;
    return coasted_out_ ? Status::stale_input : Status::ok;
  }
  /// A step of dt [s] under ego-motion image velocity `ego` was taken.
  void advance_clock(S dt, const Vec2<S>& ego) noexcept {
    since_reset_ += dt;
    ego_since_reset_ += ego * dt;
  }
  /// The two-point start, at the second measurement `z` after `reset(first_z)`: false at the
  /// same instant as the first (`first_z` becomes the mean of the two, halves first so that
  /// the sum cannot overflow); else true, with the velocity v = (z − z0 − ego displacement)/T
  /// and the covariance of (z, v), that difference quotient's: Var v = 2R/T², Cov(z, v) = R/T.
  bool second_point(const Vec2<S>& z, const Mat2<S>& r, Vec2<S>& first_z, Vec2<S>& v,
                    Eigen::Matrix<S, 4, 4>& c) const noexcept {
    if (!(since_reset_ > S(0))) {
      first_z = S(0.5) * first_z + S(0.5) * z;
      return false;
    }
    v = (z - first_z - ego_since_reset_) / since_reset_;
    c = detail::two_point_covariance(r, since_reset_);
    return true;
  }
  bool diverged_for(const FilterConfig<S>& c) const noexcept {
    return out_of_band_ >= c.divergence_steps;
  }
  /// Counts an outlier; true when it is the `max_consecutive_outliers`-th in a row, and the
  /// filter must start again at the measurement.
  bool outlier_in_a_row(const FilterConfig<S>& c) noexcept {
    return ++consecutive_outliers_ >= c.max_consecutive_outliers;
  }

  Vec2<S> ego_since_reset_ = Vec2<S>::Zero();
  S since_reset_ = S(0);
  S last_nis_ = S(0);
  bool coasted_out_ = false;
  int out_of_band_ = 0;
  int consecutive_outliers_ = 0;
  int reinitializations_ = 0;
};

}  // namespace detail

/// The shared part of a Gaussian filter of one image point under model `M`; `Derived`
/// supplies `bool propagate(S dt, const State& x0, const Covariance& p0, State& x,
/// Covariance& p) const noexcept` — its prediction of mean and covariance over dt, without the
/// ego-motion input (false: the step failed, e.g. a covariance that is not positive definite).
/// Every call after construction is `noexcept` and allocation-free. On a rejected call the
/// state is left exactly as it was.
template <class Derived, class M>
class GaussianFilter : public detail::FilterHealth<typename M::Scalar> {
 public:
  using Model = M;
  using Scalar = typename M::Scalar;
  using S = Scalar;
  static constexpr int kStateDim = M::kStateDim;
  static constexpr int kMeasurementDim = 2;
  using State = Eigen::Matrix<S, kStateDim, 1>;
  using Covariance = Eigen::Matrix<S, kStateDim, kStateDim>;
  using Measurement = Vec2<S>;
  using KalmanGain = Eigen::Matrix<S, kStateDim, 2>;
  using Gain [[deprecated("use KalmanGain (control::Gain is the law's gain)")]] = KalmanGain;

 protected:
  explicit GaussianFilter(const M& model, const FilterConfig<S>& config)
      : model_(model), config_(config) {
    config_.validate();
    r_ = Mat2<S>::Identity() * (config_.measurement_sigma * config_.measurement_sigma);
    reset(Measurement::Zero());
  }

 public:
  /// Starts from one measurement [units of z]: position z0, the rest zero with variance
  /// `initial_variance`. The next accepted `update` re-initializes from two points (the
  /// velocity from their difference), unless `reset(x0, P0)` is used instead.
  Status reset(const Measurement& z0) noexcept {
    if (!all_finite(z0)) return Status::non_finite_input;
    x_.setZero();
    x_.template head<2>() = z0;
    p_ = Covariance::Identity() * config_.initial_variance;  // thesis eq 4.8: P0 = 100 I
    first_z_ = z0;
    awaiting_second_ = true;
    this->clear_counters();
    return Status::ok;
  }

  /// Starts from a full state and covariance (e.g. a known prior in a consistency test).
  /// Refuses (invalid_argument, filter unchanged) a P₀ that is not symmetric positive
  /// semi-definite — asymmetric beyond rounding, an eigenvalue below −√ε·‖P₀‖, or a
  /// variance above `max_variance`.
  Status reset(const State& x0, const Covariance& p0) noexcept {
    if (!all_finite(x0) || !all_finite(p0)) return Status::non_finite_input;
    if (!positive_semidefinite(p0)) return Status::invalid_argument;
    x_ = x0;
    model_.normalize(x_);
    p_ = S(0.5) * (p0 + p0.transpose());  // p0 is not p_: no aliasing
    awaiting_second_ = false;
    this->clear_counters();
    return Status::ok;
  }

  /// Propagates by `dt` [s] with the known image velocity `ego` that the camera's own motion
  /// causes (L·v, [units of z per s]); with `ego` zero this is the thesis's filter. Rejects
  /// dt ≤ 0, dt < min_dt, dt > max_dt or non-finite (invalid_argument), a non-finite `ego`
  /// (non_finite_input), and a step that would make the state non-finite (degenerate). A
  /// filter that has coasted past `max_variance` returns stale_input and is not propagated.
  Status predict(S dt, const Vec2<S>& ego = Vec2<S>::Zero()) noexcept {
    if (const Status s = this->check_step(dt, ego, config_); s != Status::ok) return s;
    State x = x_;
    Covariance p = p_;
    if (!static_cast<const Derived&>(*this).propagate(dt, x_, p_, x, p)) return Status::degenerate;
    model_.add_position(x, ego * dt);
    model_.normalize(x);
    p = (S(0.5) * (p + p.transpose())).eval();  // eval: p appears transposed on the right
    if (!all_finite(x) || !all_finite(p)) return Status::degenerate;
    model_.bound_covariance(p);
    if (p.diagonal().maxCoeff() > config_.max_variance) {  // coasted too long: lost
      this->coasted_out_ = true;
      return Status::stale_input;
    }
    x_ = x;
    p_ = p;
    this->advance_clock(dt, ego);
    return Status::ok;
  }

  /// Corrects with a measured image position. Returns ok; outlier (NIS above the gate: the
  /// filter keeps its prediction, and re-initializes at `z` after `max_consecutive_outliers`
  /// in a row); non_finite_input; or degenerate (a singular innovation covariance).
  Status update(const Measurement& z) noexcept {
    if (!all_finite(z)) return Status::non_finite_input;
    if (this->coasted_out_) {  // lost by coasting: start again here
      restart_at(z);
      return Status::ok;
    }
    if (awaiting_second_) {
      Vec2<S> v;
      Eigen::Matrix<S, 4, 4> c;
      if (!this->second_point(z, r_, first_z_, v, c)) {  // the same instant: averaged
        x_.template head<2>() = first_z_;
        return Status::ok;
      }
      State x;
      Covariance p;
      model_.from_position_velocity(z, v, c, config_.initial_variance, x, p);
      if (!all_finite(x) || !all_finite(p)) return Status::degenerate;
      x_ = x;
      p_ = p;
      awaiting_second_ = false;
      return Status::ok;
    }
    const Vec2<S> nu = z - model_.position(x_);
    Mat2<S> s_inv;
    S det, nis;
    if (!detail::innovation_statistics(nu, p_, r_, s_inv, det, nis)) return Status::degenerate;
    this->record_nis(nis, config_);
    if (nis > config_.gate || !is_finite(nis)) {
      if (this->outlier_in_a_row(config_)) restart_at(z);
      return Status::outlier;
    }
    this->consecutive_outliers_ = 0;
    State x = x_;
    Covariance p = p_;
    detail::joseph_update(nu, s_inv, r_, x, p);  // eqs 3.14–3.17 / 3.41–3.42
    model_.normalize(x);
    if (!all_finite(x) || !all_finite(p)) return Status::degenerate;
    x_ = x;
    p_ = p;
    return Status::ok;
  }

  /// The filtered image position [units of z].
  Vec2<S> position() const noexcept { return model_.position(x_); }
  /// The target's own image velocity [units of z per s] (ego-motion excluded).
  Vec2<S> velocity() const noexcept { return model_.velocity(x_); }
  /// Where the point will be `tau` [s] ahead if the camera keeps causing `ego`; the state is
  /// untouched. tau ≤ 0 or non-finite input gives the current position.
  Vec2<S> position_ahead(S tau, const Vec2<S>& ego = Vec2<S>::Zero()) const noexcept {
    if (!(is_finite(tau) && tau > S(0)) || !all_finite(ego)) return position();
    State x = model_.propagate(x_, tau);
    model_.add_position(x, ego * tau);
    const Vec2<S> p = model_.position(x);
    return all_finite(p) ? p : position();
  }

  const State& state() const noexcept { return x_; }
  const Covariance& covariance() const noexcept { return p_; }
  const M& model() const noexcept { return model_; }
  const FilterConfig<S>& config() const noexcept { return config_; }
  /// True while the NIS has been outside its band for `divergence_steps` updates in a row.
  bool diverged() const noexcept { return this->diverged_for(config_); }
  /// True until the second measurement after `reset(z0)` has set the velocity.
  bool initializing() const noexcept { return awaiting_second_; }

 private:
  /// Symmetric to rounding, smallest eigenvalue ≥ −√ε ‖P‖ (‖·‖ the largest |entry| times the
  /// dimension, which bounds every eigenvalue), and no variance above max_variance.
  bool positive_semidefinite(const Covariance& p0) const noexcept {
    const S scale = p0.cwiseAbs().maxCoeff();
    if (scale == S(0)) return true;
    const S tol = std::sqrt(std::numeric_limits<S>::epsilon());
    if (!((p0 - p0.transpose()).cwiseAbs().maxCoeff() <= tol * scale)) return false;
    if (!(p0.diagonal().maxCoeff() <= config_.max_variance)) return false;
    const Covariance sym = S(0.5) * (p0 + p0.transpose()) / scale;  // unit scale: no overflow
    State lambda;
    Covariance v;
    parallax::detail::symmetric_eigen(sym, lambda, v);
    return lambda.minCoeff() >= -tol * S(kStateDim);
  }

  /// Starts again at z, counting a re-initialization (after coasting out, or outliers).
  void restart_at(const Measurement& z) noexcept {
    const int keep = this->reinitializations_ + 1;
    reset(z);
    this->reinitializations_ = keep;
  }

  M model_;
  FilterConfig<S> config_;
  Mat2<S> r_;
  State x_;
  Covariance p_;
  Vec2<S> first_z_ = Vec2<S>::Zero();
  bool awaiting_second_ = true;
};

}  // namespace parallax::predict
