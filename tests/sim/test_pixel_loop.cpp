// The closed loop fed from images: the simulator's front-end hook and true
// rig (sim/closed_loop.hpp), the render → detect front end (sim/pixel_front_end.hpp) and the
// §5.6 runs of the thesis application (apps/thesis/pixels.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "parallax/sim/pixel_front_end.hpp"
#include "thesis/pixels.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;
using namespace parallax::thesis;

using Stereo = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;

Scenario square_scenario() {
  Scenario sc;
  sc.target_points = square_target(0.04);
  sc.sensor_T_target0 = Pose<double>::Identity();
  sc.sensor_T_target0.linear() = Eigen::AngleAxisd(0.2, Vec3<double>::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Vec3<double>(0.01, -0.01, 0.4);
  sc.target_T_grasp = Pose<double>::Identity();
  sc.target_T_grasp.translation() = Vec3<double>(0, 0, -0.25);
  sc.duration = 8;
  return sc;
}

/// A front end that projects exactly, optionally losing point `drop` in every image or
/// giving it a NaN pixel.
class ExactFrontEnd final : public FrontEnd {
 public:
  ExactFrontEnd(const PinholeCamera<double>& c, const Eigen::Matrix3Xd& pts)
      : camera_(c), pts_(pts) {}
  int drop = -1;
  bool nan_instead = false;
  long calls = 0;
  void measure(double, const Pose<double>* c_T_t, int cameras, int points, double* px,
               bool* valid) override {
    ++calls;
    for (int i = 0; i < points; ++i)
      for (int k = 0; k < cameras; ++k) {
        const Projection<double> p = camera_.project(c_T_t[k] * Vec3<double>(pts_.col(i)));
        const int j = cameras * i + k;
        px[2 * j] = p.uv.x();
        px[2 * j + 1] = p.uv.y();
        valid[j] = p.status == Status::ok;
        if (i == drop) {
          if (nan_instead)
            px[2 * j] = NAN;
          else
            valid[j] = false;
        }
      }
  }

 private:
  PinholeCamera<double> camera_;
  Eigen::Matrix3Xd pts_;
};

Metrics run_stereo(CameraModel cam, const Scenario& sc, int min_points = 4) {
  Stereo::Config cfg;
  cfg.features.rig = StereoRig<double>::verged(0.12, 15 * M_PI / 180);
  cfg.law.gain = control::Gain::constant(1.0);
  cfg.min_points = min_points;
  cfg.desired = desired_features<Stereo>(cfg, cam, sc);
  Stereo servo(cfg);
  return run_closed_loop(servo, cam, ArmModel(), sc);
}

CameraModel c270() {
  CameraModel cam;
  cam.camera = PinholeCamera<double>::logitech_c270();
  return cam;
}

// The hook delivers what the front end measured: an exact front end gives the run of the
// simulator's own exact projections (every metric compared to 1e-9).
TEST(FrontEndHook, AnExactFrontEndGivesTheSimulatorsOwnRun) {
  const Scenario sc = square_scenario();
  CameraModel plain = c270(), hooked = c270();
  ExactFrontEnd fe(hooked.camera, sc.target_points);
  hooked.front_end = &fe;
  const Metrics a = run_stereo(plain, sc), b = run_stereo(hooked, sc);
  EXPECT_LT(a.convergence_time_s, 6.0);
  // The same to rounding: the hook composes the camera pose first (left_T_sensor · s_T_t).
  EXPECT_NEAR(a.convergence_time_s, b.convergence_time_s, 1e-9);
  EXPECT_NEAR(a.grasp_error_mm, b.grasp_error_mm, 1e-9);
  EXPECT_NEAR(a.max_tracking_error_px, b.max_tracking_error_px, 1e-9);
  EXPECT_NEAR(a.angular_speed_t0_deg_s, b.angular_speed_t0_deg_s, 1e-9);
  EXPECT_EQ(fe.calls, 8 * 30 + 1);  // one call per frame at 30 Hz over 8 s, t = 0 included
}

// A point the front end did not find, or gave a NaN pixel for, is masked and counted in every
// frame; the servo goes on with three points (min_points = 3) and nothing non-finite reaches it.
TEST(FrontEndHook, APointNotFoundOrNanIsMaskedAndCounted) {
  const Scenario sc = square_scenario();
  for (bool nan_instead : {false, true}) {
    CameraModel cam = c270();
    ExactFrontEnd fe(cam.camera, sc.target_points);
    fe.drop = 2;
    fe.nan_instead = nan_instead;
    cam.front_end = &fe;
    const Metrics m = run_stereo(cam, sc, 3);
    EXPECT_EQ(m.lost_point_frames, 8 * 30 + 1) << "nan " << nan_instead;
    EXPECT_LT(m.grasp_error_mm, 1.0) << "nan " << nan_instead;
    EXPECT_TRUE(std::isfinite(m.max_tracking_error_px));
  }
}

// The true rig: equal to the calibration, it changes nothing; turned, s* taught by showing
// still brings the sensor to the grasp pose, s* from the model does not (a fixed target).
TEST(TrueRig, EqualToTheCalibrationChangesNothingAndTurnedItMovesTheGoalOnlyForAModelSStar) {
  const Scenario sc = square_scenario();
  CameraModel same = c270();
  same.true_rig = StereoRig<double>::verged(0.12, 15 * M_PI / 180);
  const Metrics a = run_stereo(c270(), sc), b = run_stereo(same, sc);
  EXPECT_EQ(a.grasp_error_mm, b.grasp_error_mm);
  EXPECT_EQ(a.convergence_time_s, b.convergence_time_s);
  PixelSetup px;
  px.calibration_error_deg = 2;
  CameraModel turned = c270();
  turned.true_rig = true_rig(Camera::verged, px);
  EXPECT_GT(std::abs((turned.true_rig->right_T_sensor.linear() *
                      same.true_rig->right_T_sensor.linear().transpose())(0, 1)),
            std::sin(1.9 * M_PI / 180));
  const Metrics taught = run_stereo(turned, sc);
  turned.taught_desired = false;
  const Metrics model = run_stereo(turned, sc);
  EXPECT_LT(taught.grasp_error_mm, 1.0);
  EXPECT_GT(model.grasp_error_mm, 5.0);
  RecordProperty("model_grasp_error_mm", std::to_string(model.grasp_error_mm));
}

// What must be shown: the closed-loop grasp from rendered images, stereo + EKF (§5.6.2,
// verged rig, parallax setting, seed 1), beside the same run from exact projections. The
// detector's centroids are within 0.05 px of the rendered centres on average, no whole marker
// is missed, and the tracking error differs from the exact run's by less than 1 px.
TEST(PixelLoop, StereoEkfGraspsFromRenderedImagesBesideExactProjections) {
  const PixelRun img = run_pixel_experiment(Setting::parallax, Task::moving, Camera::verged,
                                            Ekf::id, Feed::pixels, 1);
  const PixelRun exact = run_pixel_experiment(Setting::parallax, Task::moving, Camera::verged,
                                              Ekf::id, Feed::exact, 1);
  EXPECT_TRUE(img.run.metrics.grasped);
  EXPECT_TRUE(exact.run.metrics.grasped);
  EXPECT_EQ(img.front_end.images, 2 * (15 * 30 + 1));
  EXPECT_EQ(img.front_end.whole_not_found, 0);
  EXPECT_LT(img.front_end.mean_error_px, 0.05);
  EXPECT_EQ(img.run.metrics.lost_point_frames, 0);
  EXPECT_LT(
      std::abs(img.run.metrics.max_tracking_error_px - exact.run.metrics.max_tracking_error_px),
      1.0);
  EXPECT_EQ(exact.front_end.images, 0);
  RecordProperty("images_track_px", std::to_string(img.run.metrics.max_tracking_error_px));
  RecordProperty("exact_track_px", std::to_string(exact.run.metrics.max_tracking_error_px));
  RecordProperty("detection_mean_error_px", std::to_string(img.front_end.mean_error_px));
}

// The front end is only as good as its colour test: at brightness 0.6 the fixed RGB
// tolerances find no marker (the detection table of docs/vision.md), so the servo never gets a
// frame and stops; HSV grasps. Mono, fixed target.
TEST(PixelLoop, DarkImagesStopTheRgbServoAndNotTheHsvOne) {
  PixelSetup px;
  px.render.gain = 0.6;
  px.method = vision::ColorMethod::rgb;
  const PixelRun rgb = run_pixel_experiment(Setting::parallax, Task::fixed, Camera::mono, Raw::id,
                                            Feed::pixels, 1, px);
  px.method = vision::ColorMethod::hsv;
  const PixelRun hsv = run_pixel_experiment(Setting::parallax, Task::fixed, Camera::mono, Raw::id,
                                            Feed::pixels, 1, px);
  EXPECT_EQ(rgb.run.metrics.lost_point_frames, 20 * 30 + 1);
  EXPECT_FALSE(rgb.run.metrics.grasped);
  EXPECT_TRUE(std::isinf(rgb.run.metrics.convergence_time_s));
  EXPECT_EQ(hsv.run.metrics.lost_point_frames, 0);
  EXPECT_TRUE(hsv.run.metrics.grasped);
}

/// The §5.6.2 verged run (exact feed, parallax setting) with calibration error `deg`.
Metrics calibrated_run(double deg, bool taught, unsigned seed, Predictor p = Ekf::id) {
  PixelSetup px;
  px.calibration_error_deg = deg;
  px.taught_desired = taught;
  return run_pixel_experiment(Setting::parallax, Task::moving, Camera::verged, p, Feed::exact, seed,
                              px)
      .run.metrics;
}

// Thesis §5.6.2: "if the transformation matrices are not properly calculated, there exists a
// persistent rotation velocity around z". A static rig error cannot leave one here: once the
// servo tracks, the twist that holds the image still is the one the true interaction matrix
// needs, whatever the servo's own estimate (docs/simulation.md). So, over seeds 1–10 with the
// right camera turned ±5° about its axis, the mean steady ω_z stays within 0.2°/s of zero (the
// perfect rig's seeds spread ±0.5°/s); in the fixed task it is below 0.02°/s. What the error
// does do (KF, 2°): with s* computed from the model (not taught), the grasp misses by > 15 mm
// in at least 9 of 10 seeds; with s* taught, the grasp error stays within 2 mm of the
// perfect rig's in at least 9 of 10.
TEST(PixelClaims, ARigCalibrationErrorLeavesNoSteadyWzButMovesAModelSStarsGrasp) {
  for (double deg : {5.0, -5.0}) {
    double sum = 0;
    for (unsigned seed = 1; seed <= 10; ++seed)
      sum += calibrated_run(deg, true, seed).steady_twist(5) * 180 / M_PI;
    EXPECT_LT(std::abs(sum / 10), 0.2) << deg << " deg";
  }
  int missed = 0, taught_as_perfect = 0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const double perfect = calibrated_run(0, true, seed, Kf::id).grasp_error_mm;
    missed += calibrated_run(2, false, seed, Kf::id).grasp_error_mm > 15 ? 1 : 0;
    taught_as_perfect +=
        std::abs(calibrated_run(2, true, seed, Kf::id).grasp_error_mm - perfect) < 2 ? 1 : 0;
  }
  EXPECT_GE(missed, 9);
  EXPECT_GE(taught_as_perfect, 9);
  RecordProperty("model_missed", missed);
  RecordProperty("taught_as_perfect", taught_as_perfect);
  PixelSetup px;
  px.calibration_error_deg = 5;
  const PixelRun fixed = run_pixel_experiment(Setting::parallax, Task::fixed, Camera::verged,
                                              Raw::id, Feed::exact, 1, px);
  EXPECT_LT(std::abs(fixed.run.metrics.steady_twist(5)) * 180 / M_PI, 0.02);
  EXPECT_TRUE(fixed.run.metrics.grasped);
}

}  // namespace
