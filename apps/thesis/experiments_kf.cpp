// The constant-velocity KF predictor (`Kf`, libparallax_thesis; one predictor per unit): its
// §4.2.2 moving-target runs and its forecasts of the prediction experiment.
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun Kf::moving(const detail::MovingArgs& a) {
  using namespace parallax::predict;
  using detail::make_bank;
  using detail::moving_with;
  const double f = a.cam.camera.fx;
  const bool ego = a.setup.ego_motion;
  if (a.tuning.kf_thesis_q)
    return moving_with(a, make_bank<KalmanFilter<detail::ThesisConstantVelocity>>(
                              detail::ThesisConstantVelocity(f), a.tuning, f, ego));
  return moving_with(
      a, make_bank<KalmanFilter<ConstantVelocity<double>>>(
             ConstantVelocity<double>(a.tuning.kf_acceleration_px / f), a.tuning, f, ego));
}

std::vector<Vec2<double>> Kf::forecasts(const ForecastInput& in, const PredictionSetup& s) {
  predict::KalmanFilter<predict::ConstantVelocity<double>> kf(
      predict::ConstantVelocity<double>(s.kf_acceleration), detail::forecast_config(s));
  return detail::forecasts_of(kf, in);
}

}  // namespace parallax::thesis
