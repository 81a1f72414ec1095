// The thesis's §4.2 runs (libparallax_thesis): the fixed-target runs, the moving-target
// dispatch, and the moving runs without a predictor. The other predictors' runs are in
// experiments_<predictor>.cpp, one unit each, so that they compile in parallel.
#include "thesis/experiments_impl.hpp"

namespace parallax::thesis {

ThesisRun run_thesis_fixed(Camera c, const ThesisSetup& setup, const CameraModel& cam,
                           const ArmModel& arm, bool keep_trace, int trace_every) {
  Scenario sc = thesis_fixed_scenario(c, setup, cam);
  double backoff = 0;
  (void)grasp_pose(Task::fixed, setup, cam, ThesisPixels::fixed_desired(), setup.view_margin_px,
                   &backoff);
  ThesisRun run = run_fixed_scenario(c, sc, setup, cam, arm, keep_trace, trace_every);
  run.grasp_backoff_m = backoff;
  return run;
}

ThesisRun run_fixed_scenario(Camera c, const Scenario& sc, const ThesisSetup& setup,
                             const CameraModel& cam, const ArmModel& arm, bool keep_trace,
                             int trace_every) {
  control::Proportional law;
  law.gain = control::Gain::constant(setup.fixed_gain);
  ThesisRun run = detail::run_with(c, Task::fixed, sc, predict::None{}, law, setup, cam, arm,
                                   keep_trace, trace_every);
  run.law = "p";
  return run;
}

ThesisRun run_thesis_moving(Camera c, Predictor p, MovingLaw l, const ThesisSetup& setup,
                            const PredictorTuning& tuning, const CameraModel& cam,
                            const ArmModel& arm, bool keep_trace, int trace_every) {
  const Scenario sc = thesis_moving_scenario(c, setup, cam, arm);
  double backoff = 0;
  (void)grasp_pose(Task::moving, setup, cam, ThesisPixels::grasp_desired(),
                   setup.moving_view_margin_px, &backoff);
  ThesisRun run =
      run_moving_scenario(c, p, l, sc, setup, tuning, cam, arm, keep_trace, trace_every);
  run.grasp_backoff_m = backoff;
  return run;
}

ThesisRun run_moving_scenario(Camera c, Predictor p, MovingLaw l, const Scenario& sc,
                              const ThesisSetup& setup, const PredictorTuning& tuning,
                              const CameraModel& cam, const ArmModel& arm, bool keep_trace,
                              int trace_every) {
  const detail::MovingArgs args{c, l, sc, setup, tuning, cam, arm, keep_trace, trace_every};
  ThesisRun run;
  switch (p) {
    case Predictor::kf:
      run = detail::moving_kf(args);
      break;
    case Predictor::rls:
      run = detail::moving_rls(args);
      break;
    case Predictor::ekf:
      run = detail::moving_ekf(args);
      break;
    case Predictor::ukf:
      run = detail::moving_ukf(args);
      break;
    case Predictor::raw:
      run = detail::moving_raw(args);
      break;
  }
  run.predictor = p;
  run.law = to_string(l);
  return run;
}

ThesisRun detail::moving_raw(const MovingArgs& a) { return moving_with(a, predict::None{}); }

}  // namespace parallax::thesis
