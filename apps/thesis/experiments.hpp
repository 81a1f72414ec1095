/// @file
/// Part of the thesis application (apps/thesis/, not installed): the thesis's own scene,
/// 4 points, `double`, the DENSO arm, its laws and its predictors (thesis/predictors.hpp)
/// live here, beside the programs that use them, not in the library.
/// The runs of thesis §4.2 on the closed-loop simulator, shared by `parallax_demo`, the tests
/// and the benchmarks: the fixed-target comparison (P law, eq 4.4) and the moving-target grasp
/// (PI law, eq 4.5, with a KF, EKF or RLS predictor bank; and, beyond the thesis, a UKF bank
/// and the predictor feed-forward law). Not on the control path. Declarations only: the runs are
/// compiled once into libparallax_thesis (experiments_*.cpp, one unit per predictor type), so
/// a program that includes this header does not instantiate every servo.
#pragma once

#include <string>
#include <vector>

#include "thesis/prediction_experiment.hpp"
#include "thesis/scenarios.hpp"

namespace parallax::thesis {

/// The moving-target control laws: the thesis's PI (eq 4.5) or the predictor feed-forward.
enum class MovingLaw { integral, predictor_feedforward };

inline const char* to_string(MovingLaw l) {
  return l == MovingLaw::integral ? "pi" : "predictor_ff";
}

/// One run: its metrics and, if asked for, its trace.
struct ThesisRun {
  Setting setting = Setting::parallax;
  unsigned seed = 1;  ///< the pixel-noise seed
  Camera camera = Camera::mono;
  Predictor predictor = Raw::id;
  std::string law;
  Metrics metrics;
  double depth_m = 0;  ///< the mono servo's constant depth [m] (0 for stereo: triangulated)
  double grasp_distance_m = 0;  ///< sensor–target distance at the grasp pose
  double grasp_backoff_m = 0;   ///< how far the grasp pose moved back to keep the target in view
  std::vector<TraceRow> trace;
  int image_points = 4;  ///< 4 (mono) or 8 (stereo: l1, r1, l2, r2, …)
};

/// Predictor tuning of the moving-target runs, in pixels (the servo's features are
/// normalized; `bank` converts with the camera's focal length). Thesis eqs 4.7–4.8 for R and
/// P0. The defaults are the `parallax` setting (process noises tuned in docs/estimation.md);
/// `tuning_for(Setting::thesis)` gives the thesis's.
struct PredictorTuning {
  double measurement_sigma_px = 5;    ///< R = 25 px² (eq 4.7)
  double initial_variance_px2 = 100;  ///< P0 = 100 (eq 4.8)
  /// true: the KF's Q is the thesis's eq 4.6 as printed, diag(1/4, 1/4, 1, 1)·1e-2 [px²,
  /// (px/s)²] every frame (eq 3.13 at a = 0.1, ΔT = 1 s); false: the full discrete
  /// white-acceleration Q (erratum 11) of `kf_acceleration_px` at the real frame period.
  bool kf_thesis_q = false;
  double kf_acceleration_px = 100;  ///< CV white-acceleration σ [px/s²]
  double rls_forgetting = 0.85;     ///< λ_f (1: the thesis's eq 3.20, no forgetting)
  double ct_linear_accel_px = 50;   ///< CT σ_a [px/s²] (the thesis: 5 px/s, §4.2.2)
  double ct_angular_accel = 2.0;    ///< CT σ_α [rad/s²] (the thesis: 10°/s)
  /// Frames a point may go unmeasured (predicted, and used by the servo) before the bank
  /// calls it lost and the servo leaves it out (`predict::Bank::max_missing_frames`).
  int max_missing_frames = 15;
};

/// The scene and gains of `s`: `parallax` is `ThesisSetup{}`; `thesis` changes the mono depth
/// to its constant 1 m (§4.2.1), μ_I to its 0.5 (§4.2.2, read as Σ e ΔT with its ΔT = 1 s of
/// eq 4.6) and takes the predictors' ego-motion input away. Everything else is shared.
inline ThesisSetup setup_for(Setting s) {
  ThesisSetup setup;
  if (s == Setting::thesis) {
    setup.mono_depth = 1.0;
    setup.integral_gain = 0.5;
    setup.ego_motion = false;
  }
  return setup;
}

/// The predictor tuning of `s`: `thesis` is eqs 4.6–4.8 and §4.2.2's EKF noises, RLS without
/// forgetting.
inline PredictorTuning tuning_for(Setting s) {
  PredictorTuning t;
  if (s == Setting::thesis) {
    t.kf_thesis_q = true;
    t.rls_forgetting = 1.0;
    t.ct_linear_accel_px = 5.0;
    t.ct_angular_accel = 10 * M_PI / 180;
  }
  return t;
}

namespace detail {
/// Depth of the target's centre at the grasp pose, Z* [m].
inline double desired_depth(const Scenario& sc) {
  const Vec3<double> centre = sc.target_points.rowwise().mean();
  return (sc.target_T_grasp.inverse(Eigen::Isometry) * centre).z();
}
}  // namespace detail

/// Thesis §4.2.1 with sensor `c`: P law at λ = `setup.fixed_gain`, no predictor.
ThesisRun run_thesis_fixed(Camera c, const ThesisSetup& setup = {}, const CameraModel& cam = {},
                           const ArmModel& arm = {}, bool keep_trace = false, int trace_every = 20);

/// Thesis §4.2.2 with sensor `c`, predictor `p` (one of `ThesisPredictors`: kf, ekf, rls,
/// ukf; raw = none) and law `l` (PI at λ = `setup.moving_gain`, μ_I = `setup.integral_gain`;
/// or the predictor feed-forward at the same λ). std::invalid_argument for a predictor that
/// is not in the list.
ThesisRun run_thesis_moving(Camera c, Predictor p, MovingLaw l, const ThesisSetup& setup = {},
                            const PredictorTuning& tuning = {}, const CameraModel& cam = {},
                            const ArmModel& arm = {}, bool keep_trace = false,
                            int trace_every = 20);

/// `run_thesis_fixed` on a scenario of the caller's (its grasp pose and start), e.g. the
/// §5.6 scene of thesis/pixels.hpp: sensor `c` with its rig `rig_for(c, setup, Task::fixed)`.
ThesisRun run_fixed_scenario(Camera c, const Scenario& sc, const ThesisSetup& setup,
                             const CameraModel& cam, const ArmModel& arm = {},
                             bool keep_trace = false, int trace_every = 20);

/// `run_thesis_moving` on a scenario of the caller's: the rig is `rig_for(c, setup,
/// Task::moving)`.
ThesisRun run_moving_scenario(Camera c, Predictor p, MovingLaw l, const Scenario& sc,
                              const ThesisSetup& setup, const PredictorTuning& tuning,
                              const CameraModel& cam, const ArmModel& arm = {},
                              bool keep_trace = false, int trace_every = 20);

namespace detail {
/// What every moving-target run takes, bundled for the per-predictor units.
struct MovingArgs {
  Camera camera;
  MovingLaw law;
  const Scenario& scenario;
  const ThesisSetup& setup;
  const PredictorTuning& tuning;
  const CameraModel& cam;
  const ArmModel& arm;
  bool keep_trace;
  int trace_every;
};
}  // namespace detail

/// `run_moving_scenario` with a predictor of `List`, chosen by its id (no list of cases to
/// keep: the list is the type's). std::invalid_argument naming the list for any other id.
template <class List = ThesisPredictors>
ThesisRun run_listed(Predictor p, const detail::MovingArgs& args) {
  ThesisRun run = List::visit(p, [&](auto policy) { return decltype(policy)::moving(args); });
  run.predictor = p;
  run.law = to_string(args.law);
  return run;
}

}  // namespace parallax::thesis
