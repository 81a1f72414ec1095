// The thesis's §4.2.2 moving-target runs with the constant-velocity KF bank (libparallax_thesis;
// one predictor per unit).
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun detail::moving_kf(const MovingArgs& a) {
  using namespace parallax::predict;
  const double f = a.cam.camera.fx;
  const bool ego = a.setup.ego_motion;
  if (a.tuning.kf_thesis_q)
    return moving_with(a, make_bank<KalmanFilter<ThesisConstantVelocity>>(ThesisConstantVelocity(f),
                                                                          a.tuning, f, ego));
  return moving_with(
      a, make_bank<KalmanFilter<ConstantVelocity<double>>>(
             ConstantVelocity<double>(a.tuning.kf_acceleration_px / f), a.tuning, f, ego));
}

}  // namespace parallax::thesis
