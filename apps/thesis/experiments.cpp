// The thesis's §4.2 runs (libparallax_thesis): the fixed-target runs, the moving-target
// runs by predictor id, and the runs without a predictor (`Raw`). The other predictors'
// runs are in experiments_<predictor>.cpp, one unit each, so that they compile in parallel.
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
  return run_listed(p, {c, l, sc, setup, tuning, cam, arm, keep_trace, trace_every});
}

ThesisRun Raw::moving(const detail::MovingArgs& a) {
  return detail::moving_with(a, predict::None{});
}

std::vector<Vec2<double>> Raw::forecasts(const ForecastInput& in, const PredictionSetup&) {
  return in.measurements;
}

}  // namespace parallax::thesis
