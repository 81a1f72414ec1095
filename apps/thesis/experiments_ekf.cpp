// The coordinated-turn EKF predictor (`Ekf`, libparallax_thesis; one predictor per unit): its
// §4.2.2 moving-target runs and its forecasts of the prediction experiment.
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun Ekf::moving(const detail::MovingArgs& a) {
  return detail::moving_turn<predict::ExtendedKalmanFilter>(a);
}

std::vector<Vec2<double>> Ekf::forecasts(const ForecastInput& in, const PredictionSetup& s) {
  return detail::turn_forecasts<predict::ExtendedKalmanFilter>(in, s);
}

}  // namespace parallax::thesis
