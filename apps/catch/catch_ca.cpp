// The catch Monte Carlo's constant-acceleration KF bank (one unit: it instantiates the
// servos of its own filter). A filter the thesis application does not have, added beside it
// without editing it: the bank is a policy (docs/extending.md).
#include "catch/catch_runs.hpp"
#include "thesis/experiments_impl.hpp"

namespace parallax::catching {

thesis::ThesisRun run_constant_acceleration(const Case& c, const sim::Scenario& sc,
                                            const thesis::ThesisSetup& setup,
                                            const thesis::PredictorTuning& tuning,
                                            const sim::CameraModel& cam, const sim::ArmModel& arm,
                                            bool keep_trace) {
  using Filter = predict::KalmanFilter<predict::ConstantAcceleration<double>>;
  const double f = cam.camera.fx;
  const thesis::detail::MovingArgs args{c.sensor, c.law, sc,         setup, tuning,
                                        cam,      arm,   keep_trace, 10};
  thesis::ThesisRun run = thesis::detail::moving_with(
      args, thesis::detail::make_bank<Filter>(predict::ConstantAcceleration<double>(c.jerk_px / f),
                                              tuning, f, setup.ego_motion));
  run.law = thesis::to_string(c.law);
  return run;
}

}  // namespace parallax::catching
