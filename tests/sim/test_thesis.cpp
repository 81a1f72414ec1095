// Thesis §4.2 on the closed-loop simulator: the pose fit behind the scenarios, the fixed-target
// comparison and the moving-target grasp with every predictor.
#include <gtest/gtest.h>

#include <random>

#include "thesis/experiments.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;

CameraModel demo_camera() {  // the demo's default camera: 1 px noise, quantized, 30 Hz
  CameraModel cam;
  cam.noise_px = 1.0;
  cam.quantize = true;
  return cam;
}

TEST(ThesisScenarios, FitPoseRecoversAKnownPoseFromItsPixels) {
  const CameraModel cam;
  const Points<double, 4> pts = square_target(0.05);
  std::mt19937_64 gen(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 200; ++k) {
    Pose<double> truth = Pose<double>::Identity();
    truth.linear() = so3_exp(Vec3<double>(0.4 * u(gen), 0.4 * u(gen), 0.6 * u(gen)));
    truth.translation() = Vec3<double>(0.02 * u(gen), 0.02 * u(gen), 0.12 + 0.05 * u(gen));
    Eigen::Matrix<double, 2, 4> px;
    for (int i = 0; i < 4; ++i) {
      const Vec3<double> p = truth * Vec3<double>(pts.col(i));
      px.col(i) = cam.camera.to_pixel(Vec2<double>(p.head<2>() / p.z()));
    }
    Pose<double> guess = Pose<double>::Identity();
    guess.translation() = Vec3<double>(0, 0, 0.15);
    const PoseFit fit = fit_pose<4>(cam.camera, pts, px, guess);
    ASSERT_EQ(fit.status, Status::ok) << k;
    // Gauss–Newton converges quadratically; 1e-9 m / rad is far above double round-off.
    EXPECT_LT((fit.camera_T_target.translation() - truth.translation()).norm(), 1e-9) << k;
    EXPECT_LT((fit.camera_T_target.linear() - truth.linear()).norm(), 1e-9) << k;
  }
}

// A fact about the thesis's data: its three pixel sets are views of one square (residual well
// under the 0.5 px of integer rounding), so the poses of the scenarios are determined.
TEST(ThesisScenarios, TheThesisPixelsAreViewsOfASquare) {
  const CameraModel cam;
  const Points<double, 4> pts = square_target(0.05);
  Pose<double> guess = Pose<double>::Identity();
  guess.translation() = Vec3<double>(0, 0, 0.15);
  for (const auto& px : {ThesisPixels::initial(), ThesisPixels::fixed_desired(), ThesisPixels::grasp_desired()}) {
    const PoseFit fit = fit_pose<4>(cam.camera, pts, px, guess);
    EXPECT_EQ(fit.status, Status::ok);
    EXPECT_LT(fit.rms_px, 0.5);
  }
}

TEST(ThesisScenarios, GraspPoseKeepsTheTargetInEveryImage) {
  const CameraModel cam;
  const ThesisSetup setup;
  for (Camera c : {Camera::mono, Camera::parallel, Camera::verged}) {
    double backoff = -1;
    const Pose<double> g = grasp_pose(c, setup, cam, ThesisPixels::grasp_desired(), 100, &backoff);
    EXPECT_GE(view_margin(c, setup, cam, g, square_target(setup.target_side)), 100) << to_string(c);
    EXPECT_GE(backoff, 0);
  }
  // The parallel rig cannot see the whole target at the thesis's grasp pose; the verged one can
  // (why the thesis verged its cameras, §4.2.2).
  double par = 0, ver = 0;
  (void)grasp_pose(Camera::parallel, setup, cam, ThesisPixels::grasp_desired(), 20, &par);
  (void)grasp_pose(Camera::verged, setup, cam, ThesisPixels::grasp_desired(), 20, &ver);
  EXPECT_GT(par, 0.03);
  EXPECT_EQ(ver, 0.0);
}

// §4.2.1: every sensor reaches the grasp pose from the thesis's initial pixels at λ = 0.4, and
// both stereo rigs settle (max feature error below 5 px for good) sooner than the mono camera
// with the thesis's constant 1 m depth, which overshoots. Measured (seed 1), settling: mono
// 1 m 17.7 s, mono at Z* 9.78 s, parallel 9.08 s, verged 9.95 s. Against a mono camera given
// the right depth at the goal the parallel rig is still faster, the verged one is not (its
// initial error in pixels is larger): docs/results.md.
TEST(ThesisExperiments, FixedTargetEverySensorConvergesAndStereoSettlesFirst) {
  const CameraModel cam = demo_camera();
  ThesisSetup setup;
  const ThesisRun mono = run_thesis_fixed(Camera::mono, setup, cam);
  setup.mono_depth = 1.0;
  const ThesisRun mono_1m = run_thesis_fixed(Camera::mono, setup, cam);
  setup.mono_depth = 0;
  const ThesisRun par = run_thesis_fixed(Camera::parallel, setup, cam);
  const ThesisRun ver = run_thesis_fixed(Camera::verged, setup, cam);
  for (const ThesisRun* r : {&mono, &mono_1m, &par, &ver}) {
    const Metrics& m = r->metrics;
    EXPECT_LT(m.settling_time_s, setup.fixed_duration) << to_string(r->camera);
    EXPECT_LT(m.grasp_error_mm, 1.0) << to_string(r->camera);  // a fixed target: the exact pose
    EXPECT_TRUE(m.limits_respected);
    EXPECT_EQ(m.stopped_cycles, 0);
  }
  EXPECT_LT(par.metrics.settling_time_s, mono_1m.metrics.settling_time_s);
  EXPECT_LT(ver.metrics.settling_time_s, mono_1m.metrics.settling_time_s);
  EXPECT_LT(par.metrics.settling_time_s, mono.metrics.settling_time_s);
  RecordProperty("mono_s", std::to_string(mono.metrics.settling_time_s));
  RecordProperty("mono_1m_s", std::to_string(mono_1m.metrics.settling_time_s));
  RecordProperty("parallel_s", std::to_string(par.metrics.settling_time_s));
  RecordProperty("verged_s", std::to_string(ver.metrics.settling_time_s));
}

// §4.2.2 with each predictor: both stereo rigs track better than mono (max tracking error, the
// thesis's "actual projected points minus predicted ones"), every stereo run grasps (sensor
// within 5 mm of the grasp pose at the end), no joint crosses a limit, the servo never stops.
class MovingTarget : public ::testing::TestWithParam<Predictor> {};

TEST_P(MovingTarget, StereoTracksBetterThanMonoAndGrasps) {
  const CameraModel cam = demo_camera();
  const ThesisSetup setup;
  const ThesisRun mono = run_thesis_moving(Camera::mono, GetParam(), MovingLaw::integral, setup, {}, cam);
  const ThesisRun par = run_thesis_moving(Camera::parallel, GetParam(), MovingLaw::integral, setup, {}, cam);
  const ThesisRun ver = run_thesis_moving(Camera::verged, GetParam(), MovingLaw::integral, setup, {}, cam);
  EXPECT_LT(par.metrics.max_tracking_error_px, mono.metrics.max_tracking_error_px);
  EXPECT_LT(ver.metrics.max_tracking_error_px, mono.metrics.max_tracking_error_px);
  for (const ThesisRun* r : {&par, &ver}) {
    EXPECT_TRUE(r->metrics.grasped) << to_string(r->camera) << " " << r->metrics.grasp_error_mm << " mm";
    EXPECT_LT(r->metrics.grasp_error_mm, 5.0);
  }
  for (const ThesisRun* r : {&mono, &par, &ver}) {
    EXPECT_TRUE(r->metrics.limits_respected) << to_string(r->camera);
    EXPECT_EQ(r->metrics.stopped_cycles, 0) << to_string(r->camera);
  }
  RecordProperty("mono_track_px", std::to_string(mono.metrics.max_tracking_error_px));
  RecordProperty("parallel_track_px", std::to_string(par.metrics.max_tracking_error_px));
  RecordProperty("verged_track_px", std::to_string(ver.metrics.max_tracking_error_px));
}

INSTANTIATE_TEST_SUITE_P(EveryPredictor, MovingTarget,
                         ::testing::Values(Predictor::kf, Predictor::ekf, Predictor::rls, Predictor::ukf),
                         [](const auto& info) { return std::string(to_string(info.param)); });

// Beyond the thesis: the predictor feed-forward brings every sensor within 5 px sooner than
// the PI law (measured 2.8–3.1 s vs 6.5–9.3 s or never).
TEST(ThesisExperiments, PredictorFeedForwardConvergesSoonerThanThePiLaw) {
  const CameraModel cam = demo_camera();
  for (Camera c : {Camera::mono, Camera::parallel, Camera::verged}) {
    const ThesisRun pi = run_thesis_moving(c, Predictor::kf, MovingLaw::integral, {}, {}, cam);
    const ThesisRun ff = run_thesis_moving(c, Predictor::kf, MovingLaw::predictor_feedforward, {}, {}, cam);
    // Finite first: against a PI run that never converges (inf) the comparison alone could not
    // fail (issue 11).
    EXPECT_TRUE(std::isfinite(ff.metrics.convergence_time_s)) << to_string(c);
    EXPECT_LT(ff.metrics.convergence_time_s, pi.metrics.convergence_time_s) << to_string(c);
    EXPECT_TRUE(ff.metrics.grasped) << to_string(c);
  }
}

}  // namespace
