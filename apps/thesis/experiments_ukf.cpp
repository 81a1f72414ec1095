// The coordinated-turn UKF predictor (`Ukf`, libparallax_thesis; one predictor per unit): its
// §4.2.2 moving-target runs and its forecasts of the prediction experiment.
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun Ukf::moving(const detail::MovingArgs& a) {
  return detail::moving_turn<predict::UnscentedKalmanFilter>(a);
}

std::vector<Vec2<double>> Ukf::forecasts(const ForecastInput& in, const PredictionSetup& s) {
  return detail::turn_forecasts<predict::UnscentedKalmanFilter>(in, s);
}

}  // namespace parallax::thesis
