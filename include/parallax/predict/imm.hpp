/// @file
/// The interacting multiple model (IMM) filter of an image point: two motion models of the same
/// state run side by side, a Markov chain says how often the target switches between them, and
/// each frame mixes the two estimates by the chain before predicting and weighs them by how
/// well each explained the measurement after. The usual pair is a quiet and a manoeuvring
/// constant-velocity model (a low and a high white-acceleration σ): the quiet one smooths the
/// noise while the target keeps its velocity, the manoeuvring one takes over within a frame or
/// two of a turn, a stop or a reversal. Blom and Bar-Shalom, IEEE TAC 33(8), 1988; the cycle as
/// in Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to Tracking and
/// Navigation" (2001), §11.6.6. Not in the thesis, whose filters hold one model (Chapter 3).
///
/// It is a filter of the predictor bank (`predict::Bank<ImmFilter<…>>`) like the thesis's, with
/// the same bookkeeping of `GaussianFilter` (variable dt, the ego-motion input, the two-point
/// start, gating, coasting, divergence), written for two estimates.
#pragma once

#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "parallax/predict/kalman.hpp"

namespace parallax::predict {

/// The two models of an `ImmFilter` and the Markov chain between them: the filter's `Model`.
/// Over a step dt the target leaves model i's regime with probability 1 − exp(−dt/τᵢ), τᵢ its
/// mean sojourn time, so the chain does not depend on the frame rate.
template <class MA, class MB = MA>
struct ModelPair {
  using Scalar = typename MA::Scalar;
  using S = Scalar;
  static_assert(std::is_same_v<typename MA::State, typename MB::State>,
                "parallax::predict::ModelPair: both models must have the same state");
  MA first = MA();
  MB second = MB();
  S first_sojourn = S(2);     ///< τ₁, mean time [s] in the first model's regime
  S second_sojourn = S(0.3);  ///< τ₂, mean time [s] in the second model's regime
  S second_prior = S(0.1);    ///< the second model's probability when the filter (re)starts

  /// Throws `std::invalid_argument` naming the first bad parameter and its range.
  void validate() const {
    auto fail = [](const char* what, S v) {
      std::ostringstream m;
      m << "parallax::predict::ModelPair: " << what << ", got " << v;
      throw std::invalid_argument(m.str());
    };
    if (!(is_finite(first_sojourn) && first_sojourn > S(0)))
      fail("first_sojourn must be finite and > 0 [s]", first_sojourn);
    if (!(is_finite(second_sojourn) && second_sojourn > S(0)))
      fail("second_sojourn must be finite and > 0 [s]", second_sojourn);
    if (!(is_finite(second_prior) && second_prior > S(0) && second_prior < S(1)))
      fail("second_prior must be in (0, 1)", second_prior);
  }
};

/// A quiet and a manoeuvring constant-velocity model: white-acceleration σ `quiet` and
/// `manoeuvre` [units/s²], the full discrete noise form.
template <class S>
ModelPair<ConstantVelocity<S>> manoeuvring_pair(S quiet, S manoeuvre) {
  ModelPair<ConstantVelocity<S>> m;
  m.first = ConstantVelocity<S>(quiet);
  m.second = ConstantVelocity<S>(manoeuvre);
  return m;
}

/// The IMM filter of an image point over `ModelPair<MA, MB>`. The measurement is the image
/// position (H = [I₂ 0]) with R = σ² I from `FilterConfig`. Per frame:
/// 1. mixing: c_j = Σᵢ πᵢⱼ μᵢ, μᵢ|ⱼ = πᵢⱼ μᵢ / c_j, x̂⁰_j = Σᵢ μᵢ|ⱼ x̂ᵢ,
///    P⁰_j = Σᵢ μᵢ|ⱼ (Pᵢ + (x̂ᵢ − x̂⁰_j)(x̂ᵢ − x̂⁰_j)ᵀ);
/// 2. each model predicts from its mixed estimate (x = f_j(x̂⁰_j), P = F P⁰ Fᵀ + Q_j, with the
///    ego-motion displacement), and μ becomes c;
/// 3. each model is updated (Joseph form); μ_j ∝ c_j N(ν_j; 0, S_j).
/// The output (position, velocity, the feed-forward's image velocity) is the μ-weighted
/// combination. A measurement is an outlier when neither model explains it: the smaller of
/// the two NIS above `gate`. `nis()` is the combined estimate's. Every call after construction
/// is `noexcept` and allocation-free; on a rejected call the state is left as it was.
template <class MA, class MB = MA>
class ImmFilter : public detail::FilterHealth<typename MA::Scalar> {
 public:
  using Model = ModelPair<MA, MB>;
  using Scalar = typename MA::Scalar;
  using S = Scalar;
  static constexpr int kStateDim = MA::kStateDim;
  static constexpr int kMeasurementDim = 2;
  static constexpr int kModels = 2;
  using State = Eigen::Matrix<S, kStateDim, 1>;
  using Covariance = Eigen::Matrix<S, kStateDim, kStateDim>;
  using Measurement = Vec2<S>;

  explicit ImmFilter(const Model& model = Model(),
                     const FilterConfig<S>& config = FilterConfig<S>())
      : model_(model), config_(config) {
    model_.validate();
    config_.validate();
    r_ = Mat2<S>::Identity() * (config_.measurement_sigma * config_.measurement_sigma);
    reset(Measurement::Zero());
  }

  /// Starts from one measurement, as `GaussianFilter::reset(z0)`: both models at position z0,
  /// the rest zero with variance `initial_variance`; the next update sets the velocity from two
  /// points. The mode probabilities restart at (1 − second_prior, second_prior).
  Status reset(const Measurement& z0) noexcept {
    if (!all_finite(z0)) return Status::non_finite_input;
    for (int j = 0; j < kModels; ++j) {
      x_[j].setZero();
      x_[j].template head<2>() = z0;
      p_[j] = Covariance::Identity() * config_.initial_variance;
    }
    restart_probabilities();
    first_z_ = z0;
    awaiting_second_ = true;
    this->clear_counters();
    return Status::ok;
  }

  /// Propagates by `dt` [s] with the known ego-motion image velocity `ego` [units/s]: the
  /// mixing and both models' predictions. Rejects as `GaussianFilter::predict`: dt outside
  /// [min_dt, max_dt] or non-finite (invalid_argument), a non-finite `ego` (non_finite_input),
  /// a step that would make a state non-finite (degenerate); coasted past `max_variance`:
  /// stale_input.
  Status predict(S dt, const Vec2<S>& ego = Vec2<S>::Zero()) noexcept {
    if (const Status s = this->check_step(dt, ego, config_); s != Status::ok) return s;
    // π(i, j): from model i to model j over dt.
    const S leave0 = -std::expm1(-dt / model_.first_sojourn);
    const S leave1 = -std::expm1(-dt / model_.second_sojourn);
    const S pi[2][2] = {{S(1) - leave0, leave0}, {leave1, S(1) - leave1}};
    std::array<S, kModels> c;
    std::array<State, kModels> x;
    std::array<Covariance, kModels> p;
    for (int j = 0; j < kModels; ++j) {
      c[j] = pi[0][j] * mu_[0] + pi[1][j] * mu_[1];
      if (!(c[j] > S(0))) return Status::degenerate;
      const S w0 = pi[0][j] * mu_[0] / c[j], w1 = S(1) - w0;  // μ_{0|j}, μ_{1|j}
      State mixed = x_[j] + w0 * model_.first.difference(x_[0], x_[j]) +
                    w1 * model_.first.difference(x_[1], x_[j]);
      model_.first.normalize(mixed);
      const State d0 = model_.first.difference(x_[0], mixed);
      const State d1 = model_.first.difference(x_[1], mixed);
      const Covariance pm = w0 * (p_[0] + d0 * d0.transpose()) + w1 * (p_[1] + d1 * d1.transpose());
      with_model(j, [&](const auto& m) {
        const Covariance f = m.jacobian(mixed, dt);
        x[j] = m.propagate(mixed, dt);
        p[j] = f * pm * f.transpose();
        p[j] += m.process_noise(mixed, dt);
        m.add_position(x[j], ego * dt);
        m.normalize(x[j]);
        p[j] = (S(0.5) * (p[j] + p[j].transpose())).eval();  // eval: p appears transposed
        m.bound_covariance(p[j]);
      });
      if (!all_finite(x[j]) || !all_finite(p[j])) return Status::degenerate;
      if (p[j].diagonal().maxCoeff() > config_.max_variance) {  // coasted too long: lost
        this->coasted_out_ = true;
        return Status::stale_input;
      }
    }
    const S sum = c[0] + c[1];
    x_ = x;
    p_ = p;
    mu_[0] = c[0] / sum;
    mu_[1] = c[1] / sum;
    this->advance_clock(dt, ego);
    return Status::ok;
  }

  /// Corrects with a measured image position: ok, outlier (neither model's NIS within the
  /// gate; re-initializes at `z` after `max_consecutive_outliers` in a row), non_finite_input,
  /// or degenerate.
  Status update(const Measurement& z) noexcept {
    if (!all_finite(z)) return Status::non_finite_input;
    if (this->coasted_out_) {  // lost by coasting: start again here
      restart_at(z);
      return Status::ok;
    }
    if (awaiting_second_) return start_from_two_points(z);
    std::array<Mat2<S>, kModels> s_inv;
    std::array<Vec2<S>, kModels> nu;
    std::array<S, kModels> det, nis, log_l;
    for (int j = 0; j < kModels; ++j) {
      with_model(j, [&](const auto& m) { nu[j] = z - m.position(x_[j]); });
      if (!detail::innovation_statistics(nu[j], p_[j], r_, s_inv[j], det[j], nis[j]))
        return Status::degenerate;
      log_l[j] = -S(0.5) * nis[j] - S(0.5) * std::log(det[j]);  // log N(ν; 0, S) + log 2π
    }
    S combined_nis = std::numeric_limits<S>::infinity();
    {
      Mat2<S> si;
      S d;
      const Vec2<S> nu_c = mu_[0] * nu[0] + mu_[1] * nu[1];  // z − position(): Σ μ_j = 1
      if (!detail::innovation_statistics(nu_c, covariance(), r_, si, d, combined_nis))
        combined_nis = std::numeric_limits<S>::infinity();
    }
    this->record_nis(combined_nis, config_);
    const S best = std::min(nis[0], nis[1]);
    if (best > config_.gate || !is_finite(best)) {
      if (this->outlier_in_a_row(config_)) restart_at(z);
      return Status::outlier;
    }
    this->consecutive_outliers_ = 0;
    // μ_j ∝ c_j Λ_j, with the largest log-likelihood subtracted so that nothing underflows
    // to 0/0 (a model whose NIS overflowed gets weight 0).
    const S top = std::max(log_l[0], log_l[1]);
    std::array<S, kModels> mu;
    for (int j = 0; j < kModels; ++j)
      mu[j] = is_finite(log_l[j]) ? mu_[j] * std::exp(log_l[j] - top) : S(0);
    const S sum = mu[0] + mu[1];
    if (!(sum > S(0)) || !is_finite(sum)) return Status::degenerate;
    std::array<State, kModels> x = x_;
    std::array<Covariance, kModels> p = p_;
    for (int j = 0; j < kModels; ++j) {
      detail::joseph_update(nu[j], s_inv[j], r_, x[j], p[j]);
      with_model(j, [&](const auto& m) { m.normalize(x[j]); });
      if (!all_finite(x[j]) || !all_finite(p[j])) return Status::degenerate;
    }
    x_ = x;
    p_ = p;
    mu_[0] = mu[0] / sum;
    mu_[1] = mu[1] / sum;
    return Status::ok;
  }

  /// The combined image position [units of z]: Σ μ_j position_j.
  Vec2<S> position() const noexcept {
    return mu_[0] * model_.first.position(x_[0]) + mu_[1] * model_.second.position(x_[1]);
  }
  /// The combined target image velocity [units of z per s] (ego-motion excluded): what the
  /// predictor feed-forward law takes.
  Vec2<S> velocity() const noexcept {
    return mu_[0] * model_.first.velocity(x_[0]) + mu_[1] * model_.second.velocity(x_[1]);
  }
  /// Where the point will be `tau` [s] ahead if the camera keeps causing `ego`: each model's
  /// own forecast, weighted by μ. The state is untouched; tau ≤ 0 or non-finite input gives
  /// the current position.
  Vec2<S> position_ahead(S tau, const Vec2<S>& ego = Vec2<S>::Zero()) const noexcept {
    if (!(is_finite(tau) && tau > S(0)) || !all_finite(ego)) return position();
    const Vec2<S> p = mu_[0] * model_.first.position(model_.first.propagate(x_[0], tau)) +
                      mu_[1] * model_.second.position(model_.second.propagate(x_[1], tau)) +
                      ego * tau;
    return all_finite(p) ? p : position();
  }

  /// The combined state x̂ = Σ μ_j x̂_j (differences by the first model, e.g. angles wrapped).
  State state() const noexcept {
    State x = x_[0] + mu_[1] * model_.first.difference(x_[1], x_[0]);
    model_.first.normalize(x);
    return x;
  }
  /// The combined covariance Σ μ_j (P_j + (x̂_j − x̂)(x̂_j − x̂)ᵀ).
  Covariance covariance() const noexcept {
    const State x = state();
    Covariance p = Covariance::Zero();
    for (int j = 0; j < kModels; ++j) {
      const State d = model_.first.difference(x_[j], x);
      p += mu_[j] * (p_[j] + d * d.transpose());
    }
    return p;
  }
  /// Model j's own estimate and covariance (j = 0 the first model, 1 the second).
  const State& model_state(int j) const noexcept { return x_[j == 0 ? 0 : 1]; }
  const Covariance& model_covariance(int j) const noexcept { return p_[j == 0 ? 0 : 1]; }
  /// μ_j, the probability that the target is in model j's regime (they sum to 1).
  S probability(int j) const noexcept { return mu_[j == 0 ? 0 : 1]; }

  const Model& model() const noexcept { return model_; }
  const FilterConfig<S>& config() const noexcept { return config_; }
  // nis() (here the combined estimate's), reinitializations() and coasted_out() are
  // FilterHealth's.
  /// True while the combined NIS has been outside its band for `divergence_steps` updates.
  bool diverged() const noexcept { return this->diverged_for(config_); }
  /// True until the second measurement after `reset(z0)` has set the velocity.
  bool initializing() const noexcept { return awaiting_second_; }

 private:
  /// Calls f with model j (0 the first, 1 the second): the two may be of different types.
  template <class F>
  void with_model(int j, F&& f) const noexcept {
    if (j == 0)
      f(model_.first);
    else
      f(model_.second);
  }

  /// The two-point start of both models (as `GaussianFilter::update`'s).
  Status start_from_two_points(const Measurement& z) noexcept {
    Vec2<S> v;
    Eigen::Matrix<S, 4, 4> c;
    if (!this->second_point(z, r_, first_z_, v, c)) {  // the same instant: averaged
      for (int j = 0; j < kModels; ++j) x_[j].template head<2>() = first_z_;
      return Status::ok;
    }
    std::array<State, kModels> x;
    std::array<Covariance, kModels> p;
    MA::from_position_velocity(z, v, c, config_.initial_variance, x[0], p[0]);
    MB::from_position_velocity(z, v, c, config_.initial_variance, x[1], p[1]);
    for (int j = 0; j < kModels; ++j)
      if (!all_finite(x[j]) || !all_finite(p[j])) return Status::degenerate;
    x_ = x;
    p_ = p;
    restart_probabilities();
    awaiting_second_ = false;
    return Status::ok;
  }

  void restart_probabilities() noexcept {
    mu_[0] = S(1) - model_.second_prior;
    mu_[1] = model_.second_prior;
  }

  /// Starts again at z, counting a re-initialization (after coasting out, or outliers).
  void restart_at(const Measurement& z) noexcept {
    const int keep = this->reinitializations_ + 1;
    reset(z);
    this->reinitializations_ = keep;
  }

  Model model_;
  FilterConfig<S> config_;
  Mat2<S> r_;
  std::array<State, kModels> x_;
  std::array<Covariance, kModels> p_;
  std::array<S, kModels> mu_;
  Vec2<S> first_z_ = Vec2<S>::Zero();
  bool awaiting_second_ = true;
};

}  // namespace parallax::predict
