/// @file
/// Recursive least squares on a linear image-point model (thesis §3.1.3, eqs 3.18–3.20),
/// corrected (erratum 10) and with exponential forgetting.
#pragma once

#include "parallax/predict/kalman.hpp"

namespace parallax::predict {

/// RLS as the thesis intends it once eq 3.18 propagates the estimate (erratum 10):
///   X̂_k = Φ X̂_{k−1} + G_k (Z_k − H Φ X̂_{k−1}),  G_k = L_k Hᵀ,
///   L_k = (λ_f Φ⁻ᵀ L_{k−1}⁻¹ Φ⁻¹ + Hᵀ H)⁻¹,
/// with the forgetting factor λ_f = `FilterConfig::forgetting` ∈ (0, 1] (λ_f = 1 is eq 3.20,
/// whose gain tends to zero, so it stops following a manoeuvring target; λ_f < 1 weights a
/// measurement n steps old by λ_fⁿ, a memory of about 1/(1 − λ_f) frames).
/// It is run in covariance form: P⁻ = Φ P Φᵀ / λ_f, then the Kalman update with R = σ² I.
/// By the matrix inversion lemma its gain equals G_k above with L = P/σ², so σ only scales the
/// reported covariance, the NIS and the gate; the model's process noise is not used.
template <class Model>
class RecursiveLeastSquares : public GaussianFilter<RecursiveLeastSquares<Model>, Model> {
  using Base = GaussianFilter<RecursiveLeastSquares<Model>, Model>;

 public:
  using typename Base::Covariance;
  using typename Base::S;
  using typename Base::State;
  static_assert(Model::kLinear, "parallax::predict::RecursiveLeastSquares needs a linear model");
  explicit RecursiveLeastSquares(const Model& model = Model(),
                                 const FilterConfig<S>& config = FilterConfig<S>())
      : Base(model, config) {}

  bool propagate(S dt, const State& x0, const Covariance& p0, State& x,
                 Covariance& p) const noexcept {
    const Covariance f = this->model().jacobian(x0, dt);
    x = f * x0;
    p = f * p0 * f.transpose();
    p /= this->config().forgetting;  // L_k⁻¹ = λ_f Φ⁻ᵀ L_{k−1}⁻¹ Φ⁻¹ + HᵀH (eq 3.20, erratum 10)
    return true;
  }
};

}  // namespace parallax::predict
