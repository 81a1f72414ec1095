/// @file
/// Part of the thesis application (apps/thesis/, not installed). Thesis §5.6 in
/// simulation: the experiments of the thesis's lab run from rendered images
/// through the marker detector, beside the same runs fed with exact projections.
/// - The stereo rig of §5.3: two Logitech C270 at Table 5.1's calibration (320 × 240), 12 cm
///   apart, parallel or verged.
/// - 30 Hz frames, one frame of latency.
/// - A rig calibration error that can be set.
/// - The fixed target of §5.6.1 (P law) and the moving target of §5.6.2 (PI law with a KF,
///   EKF or RLS bank), mono and stereo.
/// The scene is this project's: the thesis gives no pixels or poses for §5.6. The choices and
/// their reasons are in docs/simulation.md, "The §5.6 experiments from images".
#pragma once

#include "parallax/sim/pixel_front_end.hpp"
#include "thesis/experiments.hpp"

namespace parallax::thesis {

/// The scene, cameras and front end of the §5.6 runs. The defaults are the ones every table
/// in docs/results.md was made with.
struct PixelSetup {
  double baseline = 0.12;  ///< §5.3: the cameras "approximately 12 cm from each other" [m]
  /// Each camera turned toward the other [rad]: §5.3's "angle of about 30 degrees", read as
  /// 30° between the two optical axes (docs/simulation.md says why not 30° each).
  double verged_angle = 15 * M_PI / 180;
  double target_side = 0.04;     ///< the square the four markers sit on [m]
  double marker_radius = 0.005;  ///< [m]
  double frame_rate = 30;        ///< [Hz]
  double latency_frames = 1;     ///< capture → servo, in frames
  /// The calibration error [deg]: the right camera really sits turned about its own optical
  /// axis by this from where the servo's rig (its calibration) puts it. 0: a perfect rig.
  double calibration_error_deg = 0;
  /// s* with a calibration error: taught by showing (true) or from the calibrated model.
  bool taught_desired = true;
  /// Where the target starts, in the sensor frame: this far ahead [m], offset in x and y [m],
  /// turned about the optical axis and tilted about the sensor's x axis [deg].
  double start_distance = 0.40;
  double start_x = 0.03, start_y = -0.02;
  double start_roll_deg = 20, start_tilt_deg = 10;
  /// The grasp pose faces the target square on, centred, at the smallest distance (in 5 mm
  /// steps from 0.15 m) at which every marker's disc lies this far inside every image of the
  /// mono camera and both rigs [px]; the moving task keeps more room for the tracking lag.
  double fixed_margin_px = 15;
  double moving_margin_px = 30;
  double target_speed = 0.02;  ///< the random planar motion's typical speed [m/s]
  double fixed_duration = 20, moving_duration = 15;  ///< [s]
  RenderConfig render = default_render();
  vision::ColorMethod method = vision::ColorMethod::hsv;  ///< §5.5.2

  /// The images: sensor-like noise (σ = 2 grey levels), no blur, full brightness.
  static RenderConfig default_render() {
    RenderConfig r;
    r.noise = 2.0;
    return r;
  }
};

/// What feeds the servo: the exact projections (no noise, no rounding) or the detector's
/// centroids in rendered images.
enum class Feed { exact, pixels };

inline const char* to_string(Feed f) { return f == Feed::exact ? "exact" : "pixels"; }

/// One §5.6 run.
struct PixelRun {
  ThesisRun run;
  Task task = Task::moving;
  Feed feed = Feed::exact;
  double calibration_error_deg = 0;
  /// s* with a calibration error: taught by showing (true) or from the calibrated model.
  bool taught_desired = true;
  FrontEndStats front_end;  ///< the detector against the rendered centres (pixels feed only)
};

/// `setup_for(s)` with the §5.6 rig: both tasks' baseline and the vergence of `px`.
ThesisSetup pixel_thesis_setup(Setting s, const PixelSetup& px);

/// The simulated C270 cameras: Table 5.1, `px.frame_rate`, one frame of latency; exact.
CameraModel pixel_camera(const PixelSetup& px, unsigned seed);

/// The rig the cameras really are: the servo's rig of sensor `c` with the calibration error.
StereoRig<double> true_rig(Camera c, const PixelSetup& px);

/// The §5.6 scenario of `task` (the same start and grasp pose for every sensor; the moving
/// target's random planar path depends on `seed`). Throws if a sensor does not see every
/// marker at the start or no grasp distance up to 1 m leaves the margin.
Scenario pixel_scenario(Task task, const PixelSetup& px, const ThesisSetup& setup,
                        const CameraModel& cam, const ArmModel& arm, unsigned seed);

/// The grasp distance of `task` [m] (see `PixelSetup::fixed_margin_px`).
double pixel_grasp_distance(Task task, const PixelSetup& px, const ThesisSetup& setup,
                            const CameraModel& cam);

/// The predictors of thesis Table 5.2 (§5.6.2), the ones the moving pixel experiment runs.
using Table52Predictors = PredictorList<Kf, Ekf, Rls>;

/// One run: `task` with sensor `c`, predictor `p` (moving task: one of `Table52Predictors`;
/// the fixed task takes none), fed by `feed`, in setting `s`, pixel-noise / motion seed
/// `seed`.
PixelRun run_pixel_experiment(Setting s, Task task, Camera c, Predictor p, Feed feed, unsigned seed,
                              const PixelSetup& px = {}, bool keep_trace = false,
                              int trace_every = 20);

/// Thesis Table 5.2 (§5.6.2, the moving target): convergence time [s], sensor angular
/// [deg/s] and linear [cm/s] speed at t = 0, max tracking error [px]. The thesis's "Stereo"
/// rows are its tilted rig (Fig. 5.31), so they stand beside the verged rig here.
struct Table52Row {
  Camera camera;
  Predictor predictor;
  double convergence_s, angular_deg_s, linear_cm_s, max_tracking_px;
};
const Table52Row* table_5_2(Camera c, Predictor p);

}  // namespace parallax::thesis
