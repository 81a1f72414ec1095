/// @file
/// Internal to libparallax_thesis: the templates behind `run_thesis_fixed` and
/// `run_thesis_moving`. Each experiments_<predictor>.cpp instantiates them for one predictor
/// (the policy types of thesis/predictors.hpp).
#pragma once

#include "parallax/predict/ekf.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/predict/rls.hpp"
#include "parallax/predict/ukf.hpp"
#include "thesis/experiments.hpp"
#include "thesis/prediction_experiment.hpp"

namespace parallax::thesis {

namespace detail {

template <class F>
predict::Bank<F> make_bank(const typename F::Model& model, const PredictorTuning& t, double f,
                           bool ego_motion, double forgetting = 1.0) {
  predict::Bank<F> b;
  b.model = model;
  b.ego_motion = ego_motion;
  b.config.measurement_sigma = t.measurement_sigma_px / f;
  b.config.initial_variance = t.initial_variance_px2 / (f * f);
  b.config.forgetting = forgetting;
  b.max_missing_frames = t.max_missing_frames;
  return b;
}

template <class Features, class Depth, class Pred, class Law>
ThesisRun run_one(Camera c, const Scenario& sc, const Features& features, const Depth& depth,
                  const Pred& pred, const Law& law, const CameraModel& cam, const ArmModel& arm,
                  bool keep_trace, int trace_every, const ThesisSetup& setup) {
  // Constant-damping DLS (μ = `setup.damping`, 0.01 in the thesis's tables and
  // docs/results.md).
  using ServoT =
      servo::Servo<Features, Depth, interaction::Current, Pred, Law, pinv::DampedLeastSquares>;
  typename ServoT::Config cfg;
  cfg.features = features;
  cfg.depth = depth;
  cfg.predictor = pred;
  cfg.law = law;
  cfg.pinv = pinv::DampedLeastSquares(setup.damping);
  cfg.desired = desired_features<ServoT>(cfg, cam, sc);
  cfg.min_points = 3;  // the thesis goes on with "at least 3 feature points in view" (§4.2.2)
  cfg.stale_timeout = setup.stale_timeout;
  cfg.integrate_ego_motion = setup.integrate_ego_motion;
  cfg.prefer_measured_points = setup.prefer_measured_points;
  ServoT servo(cfg);
  ThesisRun run;
  run.camera = c;
  run.image_points = ServoT::kImagePoints;
  run.metrics =
      run_closed_loop(servo, cam, arm, sc, keep_trace ? &run.trace : nullptr, trace_every);
  run.grasp_distance_m = sc.target_T_grasp.translation().norm();
  run.seed = cam.seed;
  return run;
}

/// Runs `sc` with sensor `c` (its rig in `task`): mono at the constant depth of the setup (Z*
/// if that is ≤ 0), stereo triangulated.
template <class Pred, class Law>
ThesisRun run_with(Camera c, Task task, const Scenario& sc, const Pred& pred, const Law& law,
                   const ThesisSetup& setup, const CameraModel& cam, const ArmModel& arm,
                   bool keep_trace, int trace_every) {
  if (c == Camera::mono) {
    depth::Fixed d;
    d.z = setup.mono_depth > 0 ? setup.mono_depth : desired_depth(sc);
    ThesisRun r = run_one(c, sc, servo::MonoPoints<double, 4>{}, d, pred, law, cam, arm, keep_trace,
                          trace_every, setup);
    r.depth_m = d.z;
    return r;
  }
  servo::StereoPoints<double, 4> f;
  f.rig = rig_for(c, setup, task);
  return run_one(c, sc, f, depth::Triangulated{}, pred, law, cam, arm, keep_trace, trace_every,
                 setup);
}

}  // namespace detail

namespace detail {
/// The moving-target run with predictor `pred` under either law.
template <class Pred>
ThesisRun moving_with(const MovingArgs& a, const Pred& pred) {
  if (a.law == MovingLaw::integral) {
    control::ProportionalIntegral law;
    law.gain = control::Gain::constant(a.setup.moving_gain);
    law.integral_gain = a.setup.integral_gain;
    return run_with(a.camera, Task::moving, a.scenario, pred, law, a.setup, a.cam, a.arm,
                    a.keep_trace, a.trace_every);
  }
  control::PredictorFeedForward law;
  law.gain = control::Gain::constant(a.setup.moving_gain);
  return run_with(a.camera, Task::moving, a.scenario, pred, law, a.setup, a.cam, a.arm,
                  a.keep_trace, a.trace_every);
}

/// The coordinated-turn model of the EKF and UKF runs, its noise converted from pixels.
inline predict::CoordinatedTurn<double> turn_model(const MovingArgs& a) {
  const double f = a.cam.camera.fx;
  return predict::CoordinatedTurn<double>(a.tuning.ct_linear_accel_px / f,
                                          a.tuning.ct_angular_accel);
}

/// The moving-target run with coordinated-turn filter `Filter` (the EKF's and UKF's units).
template <template <class> class Filter>
ThesisRun moving_turn(const MovingArgs& a) {
  const double f = a.cam.camera.fx;
  return moving_with(a, make_bank<Filter<predict::CoordinatedTurn<double>>>(turn_model(a), a.tuning,
                                                                            f, a.setup.ego_motion));
}

/// The prediction experiment's forecasts of coordinated-turn filter `Filter`.
template <template <class> class Filter>
std::vector<Vec2<double>> turn_forecasts(const ForecastInput& in, const PredictionSetup& s) {
  Filter<predict::CoordinatedTurn<double>> filter(
      predict::CoordinatedTurn<double>(s.ct_linear_accel, s.ct_angular_accel), forecast_config(s));
  return forecasts_of(filter, in);
}

/// The thesis's KF model as written (`PredictorTuning::kf_thesis_q`): constant velocity with
/// the fixed process noise of eq 4.6, Q = diag(1/4, 1/4, 1, 1)·1e-2 in pixels (eq 3.13 at
/// a = 0.1, ΔT = 1 s) added every frame whatever the frame period, scaled by 1/f² to the
/// servo's normalized coordinates.
struct ThesisConstantVelocity : predict::ConstantVelocity<double> {
  explicit ThesisConstantVelocity(double f = 1.0)
      : predict::ConstantVelocity<double>(0.1, predict::NoiseForm::diagonal),
        inv_f2(1.0 / (f * f)) {}
  double inv_f2;
  Covariance process_noise(const State&, double) const noexcept {
    Covariance q = Covariance::Zero();
    q(0, 0) = q(1, 1) = 0.25e-2 * inv_f2;
    q(2, 2) = q(3, 3) = 1e-2 * inv_f2;
    return q;
  }
};
}  // namespace detail

}  // namespace parallax::thesis
