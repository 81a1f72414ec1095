// The constant-velocity RLS predictor (`Rls`, libparallax_thesis; one predictor per unit): its
// §4.2.2 moving-target runs and its forecasts of the prediction experiment.
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun Rls::moving(const detail::MovingArgs& a) {
  using namespace parallax::predict;
  const double f = a.cam.camera.fx;
  return detail::moving_with(a, detail::make_bank<RecursiveLeastSquares<ConstantVelocity<double>>>(
                                    ConstantVelocity<double>(1.0), a.tuning, f, a.setup.ego_motion,
                                    a.tuning.rls_forgetting));
}

std::vector<Vec2<double>> Rls::forecasts(const ForecastInput& in, const PredictionSetup& s) {
  predict::FilterConfig<double> cfg = detail::forecast_config(s);
  cfg.forgetting = s.rls_forgetting;
  predict::RecursiveLeastSquares<predict::ConstantVelocity<double>> rls(
      predict::ConstantVelocity<double>(1.0), cfg);
  return detail::forecasts_of(rls, in);
}

}  // namespace parallax::thesis
