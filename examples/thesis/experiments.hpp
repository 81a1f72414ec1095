/// @file
/// The runs of thesis §4.2 on the closed-loop simulator, shared by `parallax_demo`, the tests
/// and the benchmarks: the fixed-target comparison (P law, eq 4.4) and the moving-target grasp
/// (PI law, eq 4.5, with a KF, EKF or RLS predictor bank; and, beyond the thesis, a UKF bank
/// and the predictor feed-forward law). Not on the control path.
#pragma once

#include <string>
#include <vector>

#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"
#include "parallax/sim/prediction_experiment.hpp"
#include "parallax/sim/thesis_scenarios.hpp"

namespace parallax::sim {

/// The moving-target control laws: the thesis's PI (eq 4.5) or the predictor feed-forward.
enum class MovingLaw { integral, predictor_feedforward };

inline const char* to_string(MovingLaw l) {
  return l == MovingLaw::integral ? "pi" : "predictor_ff";
}

/// One run: its metrics and, if asked for, its trace.
struct ThesisRun {
  Camera camera = Camera::mono;
  Predictor predictor = Predictor::raw;
  std::string law;
  Metrics metrics;
  double grasp_distance_m = 0;  ///< sensor–target distance at the grasp pose
  double grasp_backoff_m = 0;   ///< how far the grasp pose moved back to keep the target in view
  std::vector<TraceRow> trace;
  int image_points = 4;  ///< 4 (mono) or 8 (stereo: l1, r1, l2, r2, …)
};

/// Predictor tuning of the moving-target runs, in pixels (the servo's features are
/// normalized; `bank` converts with the camera's focal length). Thesis eqs 4.7–4.8 for R and
/// P0; the process noises are those tuned in docs/estimation.md.
struct PredictorTuning {
  double measurement_sigma_px = 5;   ///< R = 25 px² (eq 4.7)
  double initial_variance_px2 = 100;  ///< P0 = 100 (eq 4.8)
  double kf_acceleration_px = 100;   ///< CV white-acceleration σ [px/s²]
  double rls_forgetting = 0.85;      ///< λ_f
  double ct_linear_accel_px = 50;    ///< CT σ_a [px/s²]
  double ct_angular_accel = 2.0;     ///< CT σ_α [rad/s²]
};

namespace detail {

template <class F>
predict::Bank<F> make_bank(const typename F::Model& model, const PredictorTuning& t, double f,
                           double forgetting = 1.0) {
  predict::Bank<F> b;
  b.model = model;
  b.config.measurement_sigma = t.measurement_sigma_px / f;
  b.config.initial_variance = t.initial_variance_px2 / (f * f);
  b.config.forgetting = forgetting;
  return b;
}

template <class Features, class Depth, class Pred, class Law>
ThesisRun run_one(Camera c, const Scenario& sc, const Features& features, const Depth& depth,
                  const Pred& pred, const Law& law, const CameraModel& cam, const ArmModel& arm,
                  bool keep_trace, int trace_every) {
  // Constant-damping DLS (μ = 0.01), the policy docs/results.md was measured with.
  using ServoT = Servo<Features, Depth, interaction::Current, Pred, Law, pinv::DampedLeastSquares>;
  typename ServoT::Config cfg;
  cfg.features = features;
  cfg.depth = depth;
  cfg.predictor = pred;
  cfg.law = law;
  cfg.desired = desired_features<ServoT>(cfg, cam, sc);
  cfg.min_points = 3;  // the thesis goes on with "at least 3 feature points in view" (§4.2.2)
  ServoT servo(cfg);
  ThesisRun run;
  run.camera = c;
  run.image_points = ServoT::kImagePoints;
  run.metrics = run_closed_loop(servo, cam, arm, sc, keep_trace ? &run.trace : nullptr, trace_every);
  run.grasp_distance_m = sc.target_T_grasp.translation().norm();
  return run;
}

/// Depth of the target's centre at the grasp pose, Z* [m].
inline double desired_depth(const Scenario& sc) {
  const Vec3<double> centre = sc.target_points.rowwise().mean();
  return (sc.target_T_grasp.inverse(Eigen::Isometry) * centre).z();
}

/// Runs `sc` with sensor `c`: mono at the constant depth of the setup (Z* if that is ≤ 0),
/// stereo triangulated.
template <class Pred, class Law>
ThesisRun run_with(Camera c, const Scenario& sc, const Pred& pred, const Law& law,
                   const ThesisSetup& setup, const CameraModel& cam, const ArmModel& arm,
                   bool keep_trace, int trace_every) {
  if (c == Camera::mono) {
    depth::Fixed d;
    d.z = setup.mono_depth > 0 ? setup.mono_depth : desired_depth(sc);
    return run_one(c, sc, MonoPoints<double, 4>{}, d, pred, law, cam, arm, keep_trace, trace_every);
  }
  StereoPoints<double, 4> f;
  f.rig = rig_for(c, setup);
  return run_one(c, sc, f, depth::Triangulated{}, pred, law, cam, arm, keep_trace, trace_every);
}

template <class Law>
ThesisRun run_with_predictor(Camera c, Predictor p, const Scenario& sc, const Law& law,
                             const ThesisSetup& setup, const PredictorTuning& t,
                             const CameraModel& cam, const ArmModel& arm, bool keep_trace,
                             int trace_every) {
  using namespace parallax::predict;
  const double f = cam.camera.fx;
  const CoordinatedTurn<double> ct(t.ct_linear_accel_px / f, t.ct_angular_accel);
  switch (p) {
    case Predictor::kf:
      return run_with(c, sc, make_bank<KalmanFilter<ConstantVelocity<double>>>(
                                 ConstantVelocity<double>(t.kf_acceleration_px / f), t, f),
                      law, setup, cam, arm, keep_trace, trace_every);
    case Predictor::rls:
      return run_with(c, sc, make_bank<RecursiveLeastSquares<ConstantVelocity<double>>>(
                                 ConstantVelocity<double>(1.0), t, f, t.rls_forgetting),
                      law, setup, cam, arm, keep_trace, trace_every);
    case Predictor::ekf:
      return run_with(c, sc, make_bank<ExtendedKalmanFilter<CoordinatedTurn<double>>>(ct, t, f),
                      law, setup, cam, arm, keep_trace, trace_every);
    case Predictor::ukf:
      return run_with(c, sc, make_bank<UnscentedKalmanFilter<CoordinatedTurn<double>>>(ct, t, f),
                      law, setup, cam, arm, keep_trace, trace_every);
    case Predictor::raw:
      break;
  }
  return run_with(c, sc, predict::None{}, law, setup, cam, arm, keep_trace, trace_every);
}

}  // namespace detail

/// Thesis §4.2.1 with sensor `c`: P law at λ = `setup.fixed_gain`, no predictor.
inline ThesisRun run_thesis_fixed(Camera c, const ThesisSetup& setup = {}, const CameraModel& cam = {},
                                  const ArmModel& arm = {}, bool keep_trace = false,
                                  int trace_every = 20) {
  Scenario sc = thesis_fixed_scenario(c, setup, cam);
  double backoff = 0;
  (void)grasp_pose(c, setup, cam, ThesisPixels::fixed_desired(), setup.view_margin_px, &backoff);
  control::Proportional law;
  law.gain = control::Gain::constant(setup.fixed_gain);
  ThesisRun run = detail::run_with(c, sc, predict::None{}, law, setup, cam, arm, keep_trace, trace_every);
  run.law = "p";
  run.grasp_backoff_m = backoff;
  return run;
}

/// Thesis §4.2.2 with sensor `c`, predictor `p` (kf, ekf, rls, ukf; raw = none) and law `l`
/// (PI at λ = `setup.moving_gain`, μ_I = `setup.integral_gain`; or the predictor feed-forward
/// at the same λ).
inline ThesisRun run_thesis_moving(Camera c, Predictor p, MovingLaw l, const ThesisSetup& setup = {},
                                   const PredictorTuning& tuning = {}, const CameraModel& cam = {},
                                   const ArmModel& arm = {}, bool keep_trace = false,
                                   int trace_every = 20) {
  const Scenario sc = thesis_moving_scenario(c, setup, cam, arm);
  double backoff = 0;
  (void)grasp_pose(c, setup, cam, ThesisPixels::grasp_desired(), setup.moving_view_margin_px, &backoff);
  ThesisRun run;
  if (l == MovingLaw::integral) {
    control::ProportionalIntegral law;
    law.gain = control::Gain::constant(setup.moving_gain);
    law.integral_gain = setup.integral_gain;
    run = detail::run_with_predictor(c, p, sc, law, setup, tuning, cam, arm, keep_trace, trace_every);
  } else {
    control::PredictorFeedForward law;
    law.gain = control::Gain::constant(setup.moving_gain);
    run = detail::run_with_predictor(c, p, sc, law, setup, tuning, cam, arm, keep_trace, trace_every);
  }
  run.predictor = p;
  run.law = to_string(l);
  run.grasp_backoff_m = backoff;
  return run;
}

}  // namespace parallax::sim
