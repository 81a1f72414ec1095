/// @file
/// Part of the thesis application (examples/thesis/, not installed): the thesis's own scene,
/// 4 points, `double`, the DENSO arm and closed lists of its predictors and laws live here,
/// beside the programs that use them, not in the library (issue 10).
/// The runs of thesis §4.2 on the closed-loop simulator, shared by `parallax_demo`, the tests
/// and the benchmarks: the fixed-target comparison (P law, eq 4.4) and the moving-target grasp
/// (PI law, eq 4.5, with a KF, EKF or RLS predictor bank; and, beyond the thesis, a UKF bank
/// and the predictor feed-forward law). Not on the control path. Declarations only: the runs are
/// compiled once into libparallax_thesis (experiments_*.cpp, one unit per predictor), so a
/// program that includes this header does not instantiate every servo (issue 10).
#pragma once

#include <string>
#include <vector>

#include "thesis/prediction_experiment.hpp"
#include "thesis/scenarios.hpp"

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
/// Depth of the target's centre at the grasp pose, Z* [m].
inline double desired_depth(const Scenario& sc) {
  const Vec3<double> centre = sc.target_points.rowwise().mean();
  return (sc.target_T_grasp.inverse(Eigen::Isometry) * centre).z();
}
}  // namespace detail

/// Thesis §4.2.1 with sensor `c`: P law at λ = `setup.fixed_gain`, no predictor.
ThesisRun run_thesis_fixed(Camera c, const ThesisSetup& setup = {}, const CameraModel& cam = {},
                           const ArmModel& arm = {}, bool keep_trace = false, int trace_every = 20);

/// Thesis §4.2.2 with sensor `c`, predictor `p` (kf, ekf, rls, ukf; raw = none) and law `l`
/// (PI at λ = `setup.moving_gain`, μ_I = `setup.integral_gain`; or the predictor feed-forward
/// at the same λ).
ThesisRun run_thesis_moving(Camera c, Predictor p, MovingLaw l, const ThesisSetup& setup = {},
                            const PredictorTuning& tuning = {}, const CameraModel& cam = {},
                            const ArmModel& arm = {}, bool keep_trace = false,
                            int trace_every = 20);

}  // namespace parallax::sim
