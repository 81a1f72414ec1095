/// @file
/// The unscented Kalman filter (beyond the thesis) over the same model types as the EKF.
#pragma once

#include <Eigen/Cholesky>

#include "parallax/predict/ekf.hpp"

namespace parallax::predict {

/// Unscented Kalman filter: the motion is propagated through 2n + 1 sigma points (scaled
/// unscented transform, `FilterConfig::ukf_alpha/beta/kappa`; the defaults α = 1, β = 2, κ = 0
/// give non-negative weights, so the predicted covariance stays positive semi-definite), with
/// angles averaged through the model's wrapped `difference`. The measurement is the linear
/// image position, for which the unscented update equals the Kalman one, so the update is
/// the shared Joseph form.
template <class Model>
class UnscentedKalmanFilter : public GaussianFilter<UnscentedKalmanFilter<Model>, Model> {
  using Base = GaussianFilter<UnscentedKalmanFilter<Model>, Model>;

 public:
  using typename Base::Covariance;
  using typename Base::S;
  using typename Base::State;
  explicit UnscentedKalmanFilter(const Model& model = Model(),
                                 const FilterConfig<S>& config = FilterConfig<S>())
      : Base(model, config) {}

  /// Unscented transform of the motion (Julier–Uhlmann, scaled; Wan–van der Merwe weights).
  bool propagate(S dt, const State& x0, const Covariance& p0, State& x,
                 Covariance& p) const noexcept {
    constexpr int n = Base::kStateDim;
    const Model& model = this->model();
    const FilterConfig<S>& c = this->config();
    const S alpha = c.ukf_alpha, beta = c.ukf_beta, kappa = c.ukf_kappa;
    const S lambda = alpha * alpha * (S(n) + kappa) - S(n);
    const S spread = S(n) + lambda;
    const Eigen::LLT<Covariance> llt(p0 * spread);
    if (llt.info() != Eigen::Success) return false;
    const Covariance root = llt.matrixL();
    Eigen::Matrix<S, n, 2 * n + 1> sigma;
    sigma.col(0) = model.propagate(x0, dt);
    for (int i = 0; i < n; ++i) {
      State plus = x0 + root.col(i), minus = x0 - root.col(i);
      model.normalize(plus);
      model.normalize(minus);
      sigma.col(1 + i) = model.propagate(plus, dt);
      sigma.col(1 + n + i) = model.propagate(minus, dt);
    }
    const S w0m = lambda / spread;
    const S w0c = w0m + (S(1) - alpha * alpha + beta);
    const S wi = S(1) / (S(2) * spread);
    // Mean as the reference sigma point plus the weighted mean of wrapped differences.
    const State ref = sigma.col(0);
    State mean_diff = State::Zero();
    for (int i = 1; i < 2 * n + 1; ++i) mean_diff += wi * model.difference(sigma.col(i), ref);
    x = ref + mean_diff;
    model.normalize(x);
    p = model.process_noise(x0, dt);
    const State d0 = model.difference(ref, x);
    p += w0c * d0 * d0.transpose();
    for (int i = 1; i < 2 * n + 1; ++i) {
      const State d = model.difference(sigma.col(i), x);
      p += wi * d * d.transpose();
    }
    return all_finite(x) && all_finite(p);
  }
};

}  // namespace parallax::predict
