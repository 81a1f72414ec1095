// The catch Monte Carlo's constant-acceleration KF bank (one unit: it instantiates the
// servos of its own filter). A filter the thesis application does not have, added beside it
// without editing it: the bank is a policy (docs/extending.md).
#include "catch/own_bank.hpp"

namespace parallax::catching {

thesis::ThesisRun run_constant_acceleration(const Case& c, const sim::Scenario& sc,
                                            const thesis::ThesisSetup& setup,
                                            const thesis::PredictorTuning& tuning,
                                            const sim::CameraModel& cam, const sim::ArmModel& arm,
                                            bool keep_trace) {
  using Filter = predict::KalmanFilter<predict::ConstantAcceleration<double>>;
  const double f = cam.camera.fx;  // the bank runs in normalized coordinates: σ in px / f
  return run_own_bank<Filter>(c, predict::ConstantAcceleration<double>(c.jerk_px / f), sc, setup,
                              tuning, cam, arm, keep_trace);
}

}  // namespace parallax::catching
