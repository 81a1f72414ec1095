// The thesis's §4.2.2 moving-target runs with the coordinated-turn EKF bank (libparallax_thesis;
// one predictor per unit).
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun detail::moving_ekf(const MovingArgs& a) {
  using namespace parallax::predict;
  const double f = a.cam.camera.fx;
  return moving_with(a, make_bank<ExtendedKalmanFilter<CoordinatedTurn<double>>>(
                            turn_model(a), a.tuning, f, a.setup.ego_motion));
}

}  // namespace parallax::thesis
