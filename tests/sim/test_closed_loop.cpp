#include <gtest/gtest.h>

#include "parallax/predict/feature_bank.hpp"
#include "parallax/predict/kalman.hpp"
#include "parallax/sim/closed_loop.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;

Scenario fixed_scenario() {
  Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0, 0, 0, 0;
  sc.sensor_T_target0 = Pose<double>::Identity();
  // Start 0.4 m from a 10 cm square, yawed 0.2 rad and tilted 0.05 rad; grasp 0.25 m in front
  // of it. (A verged 30° rig keeps the square in both images only this close and this
  // centred: its axes cross 9.5 cm ahead.)
  sc.sensor_T_target0.linear() = (Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  sc.sensor_T_target0.translation() = Eigen::Vector3d(0.01, -0.01, 0.4);
  sc.target_T_grasp = Pose<double>::Identity();
  sc.target_T_grasp.translation() = Eigen::Vector3d(0, 0, -0.25);
  sc.duration = 15;
  return sc;
}

template <class ServoT>
Metrics run(typename ServoT::Config cfg, const Scenario& sc, double gain,
            const CameraModel& cam = {}) {
  cfg.law.gain = control::Gain::constant(gain);
  cfg.desired = desired_features<ServoT>(cfg, cam, sc);
  ServoT servo(cfg);
  return run_closed_loop(servo, cam, ArmModel(), sc);
}

TEST(ClosedLoop, FixedTargetConvergesWithMonoParallelAndVergedOnTheDensoArm) {
  const Scenario sc = fixed_scenario();
  using Mono = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;
  using Stereo = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;
  Mono::Config mc;
  mc.depth.z = 1.0;
  Stereo::Config pc, vc;
  pc.features.rig = StereoRig<double>::parallel(0.08);
  vc.features.rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  const Metrics mono = run<Mono>(mc, sc, 1.0);
  const Metrics par = run<Stereo>(pc, sc, 1.0);
  const Metrics ver = run<Stereo>(vc, sc, 1.0);
  for (const Metrics* m : {&mono, &par, &ver}) {
    EXPECT_LT(m->convergence_time_s, 10.0);  // to 5 px, at λ = 1
    EXPECT_TRUE(m->limits_respected);
    EXPECT_LT(m->grasp_error_mm, 1.0);  // a fixed target: the exact pose, not just 5 mm
    EXPECT_EQ(m->stopped_cycles, 0);
    EXPECT_GT(m->linear_speed_t0_cm_s, 0.0);
  }
  RecordProperty("mono_s", std::to_string(mono.convergence_time_s));
  RecordProperty("parallel_s", std::to_string(par.convergence_time_s));
  RecordProperty("verged_s", std::to_string(ver.convergence_time_s));
}

using Stereo4 = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;

Stereo4::Config verged_config() {
  Stereo4::Config c;
  c.features.rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  return c;
}

// A catch needs the dwell: a target already at the grasp pose is caught once the dwell has
// passed, not at t = 0; with an orientation tolerance it cannot meet, never.
TEST(ClosedLoop, CatchNeedsTheDwellAndTheOrientation) {
  Scenario sc = fixed_scenario();
  sc.sensor_T_target0 = sc.target_T_grasp.inverse(Eigen::Isometry);
  sc.duration = 2;
  sc.grasp_dwell_s = 0.3;
  const Metrics m = run<Stereo4>(verged_config(), sc, 1.0);
  EXPECT_TRUE(m.caught);
  EXPECT_NEAR(m.catch_time_s, 0.3, 1.5e-3);
  EXPECT_LT(m.catch_error_mm, 0.1);
  EXPECT_LT(m.catch_error_deg, 0.01);
  EXPECT_EQ(m.final_status, Status::ok);
  // Start 3° off about the optical axis, then hold the servo all but still (λ = 1e-6): within 5 mm
  // all the time but never within 2°.
  sc.sensor_T_target0.linear() =
      Eigen::AngleAxisd(3 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Metrics off = run<Stereo4>(verged_config(), sc, 1e-6);
  EXPECT_FALSE(off.caught);
  EXPECT_NEAR(off.catch_error_deg, 3.0, 0.01);
  EXPECT_LT(off.grasp_error_mm, 5.0);
  EXPECT_TRUE(std::isinf(off.catch_time_s));
  // The servo's own error is above converged_px at the end: not reported ok.
  EXPECT_EQ(off.final_status, Status::not_converged);
}

// The catch scenes' 3.76 cm square, the sensor 6° around it from its grasp pose (about the
// target's centre, its y axis), for 1 s.
Scenario orbit_scenario() {
  Scenario sc = fixed_scenario();
  sc.target_points *= 0.0376 / 0.1;
  Pose<double> orbit = Pose<double>::Identity();
  orbit.linear() = Eigen::AngleAxisd(6 * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
  sc.sensor_T_target0 = sc.target_T_grasp.inverse(Eigen::Isometry) * orbit;
  sc.duration = 1;
  return sc;
}

// A sensor held 6° around the catch scenes' 3.76 cm square from its grasp pose (26 mm away, no
// image point 5 px off): the feature error alone would end ok; the stereo pose check reads the
// offset from the frames and ends not_converged. Turned off, the run says ok.
TEST(ClosedLoop, AnOrbitAwayFromTheGraspIsNotReportedOk) {
  Scenario sc = orbit_scenario();
  CameraModel cam;
  cam.noise_px = 0.5;
  const Metrics m = run<Stereo4>(verged_config(), sc, 1e-6, cam);
  EXPECT_NEAR(m.grasp_error_mm, 26.2, 0.1);  // 0.25 m · 2 sin 3°
  EXPECT_LT(m.final_error_px, sc.converged_px);
  EXPECT_NEAR(m.pose_offset_mm, m.grasp_error_mm, 3.0);
  EXPECT_EQ(m.final_status, Status::not_converged);
  RecordProperty("final_error_px", std::to_string(m.final_error_px));
  RecordProperty("pose_offset_mm", std::to_string(m.pose_offset_mm));
  sc.pose_check_mm = INFINITY;
  const Metrics off = run<Stereo4>(verged_config(), sc, 1e-6, cam);
  EXPECT_EQ(off.final_status, Status::ok);
  EXPECT_NEAR(off.pose_offset_mm, m.pose_offset_mm, 1e-9);  // still measured, not acted on
  // Two cameras fix the pose better than one: 1.1 mm here, against 3.7 mm for one camera at
  // its grasp pose through the same noise (below).
  EXPECT_GT(m.pose_offset_sd_mm, 0.0);
  EXPECT_LT(m.pose_offset_sd_mm, 2.0);
  RecordProperty("pose_offset_sd_mm", std::to_string(m.pose_offset_sd_mm));
}

// The same orbit seen by one camera at the grasp's depth (Z* = 0.25 m): its points move by
// about half a pixel, and the mono pose check (the fit of the goal's points at Z* to each frame,
// averaged over the dwell's frames) still reads the offset through 0.5 px of noise.
TEST(ClosedLoop, AMonoOrbitAwayFromTheGraspIsNotReportedOk) {
  using Mono4 = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;
  Scenario sc = orbit_scenario();
  CameraModel cam;
  cam.noise_px = 0.5;
  Mono4::Config mc;
  mc.depth.z = 0.25;
  const Metrics m = run<Mono4>(mc, sc, 1e-6, cam);
  EXPECT_NEAR(m.grasp_error_mm, 26.2, 0.1);
  EXPECT_LT(m.final_error_px, sc.converged_px);
  EXPECT_NEAR(m.pose_offset_mm, m.grasp_error_mm, 8.0);
  EXPECT_EQ(m.final_status, Status::not_converged);
  RecordProperty("final_error_px", std::to_string(m.final_error_px));
  RecordProperty("pose_offset_mm", std::to_string(m.pose_offset_mm));
  sc.pose_check_mm = INFINITY;
  const Metrics off = run<Mono4>(mc, sc, 1e-6, cam);
  EXPECT_EQ(off.final_status, Status::ok);
  // At the grasp pose itself the check reads the noise only.
  sc.pose_check_mm = 15;
  sc.sensor_T_target0 = sc.target_T_grasp.inverse(Eigen::Isometry);
  const Metrics at = run<Mono4>(mc, sc, 1e-6, cam);
  EXPECT_LT(at.pose_offset_mm, 8.0);
  EXPECT_EQ(at.final_status, Status::ok);
  RecordProperty("at_grasp_pose_offset_mm", std::to_string(at.pose_offset_mm));
  EXPECT_GT(at.pose_offset_sd_mm, 0.5);  // the noise the fits' residuals show
  EXPECT_LT(at.pose_offset_mm + sc.pose_check_sigmas * at.pose_offset_sd_mm, 15.0);
  RecordProperty("at_grasp_pose_offset_sd_mm", std::to_string(at.pose_offset_sd_mm));
}

// One camera at its grasp pose through 1 px of noise: the dwell's mean offset reads under the
// 15 mm, but its own standard deviation (from the fits' covariance and the noise their
// residuals show) does not let it tell that at three of them, so the run is not reported ok.
// Checking the offset alone (pose_check_sigmas = 0), the same run says ok.
TEST(ClosedLoop, AMonoPoseTheImageCannotVouchForIsNotReportedOk) {
  using Mono4 = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed>;
  Scenario sc = orbit_scenario();
  sc.sensor_T_target0 = sc.target_T_grasp.inverse(Eigen::Isometry);
  CameraModel cam;
  cam.noise_px = 1.0;
  Mono4::Config mc;
  mc.depth.z = 0.25;
  const Metrics m = run<Mono4>(mc, sc, 1e-6, cam);
  EXPECT_LT(m.grasp_error_mm, 0.1);
  EXPECT_LT(m.pose_offset_mm, sc.pose_check_mm);
  EXPECT_GT(m.pose_offset_mm + 3 * m.pose_offset_sd_mm, sc.pose_check_mm);
  EXPECT_EQ(m.final_status, Status::not_converged);
  RecordProperty("pose_offset_mm", std::to_string(m.pose_offset_mm));
  RecordProperty("pose_offset_sd_mm", std::to_string(m.pose_offset_sd_mm));
  sc.pose_check_sigmas = 0;
  const Metrics off = run<Mono4>(mc, sc, 1e-6, cam);
  EXPECT_EQ(off.final_status, Status::ok);
  EXPECT_NEAR(off.pose_offset_sd_mm, m.pose_offset_sd_mm, 1e-9);  // still measured
}

// The target jumps 1 cm sideways at 0.95 s, after the servo has held the grasp pose; the run
// ends at 1 s. Its filters refuse the two frames that show the jump as outliers and keep
// predicting s*, so the servo's own error stays small, and two frames of the dwell's ten move
// the mean pose offset too little for the pose check. The refused newest frame ends it
// not_converged. Without the jump the same run says ok.
TEST(ClosedLoop, ANewestFrameTheFiltersRefuseIsNotReportedOk) {
  using Kf = predict::Bank<predict::KalmanFilter<predict::ConstantVelocity<double>>>;
  using ServoT =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated, interaction::Current, Kf>;
  Scenario sc = fixed_scenario();
  sc.sensor_T_target0 = sc.target_T_grasp.inverse(Eigen::Isometry);
  sc.duration = 1;
  ServoT::Config c;
  c.features.rig = StereoRig<double>::verged(0.11, 30 * M_PI / 180);
  const double f = CameraModel().camera.fx;  // the filters work in normalized coordinates
  c.predictor.config.measurement_sigma = 1.0 / f;
  c.predictor.config.initial_variance = 100 / (f * f);
  const Metrics still = run<ServoT>(c, sc, 1.0);
  EXPECT_EQ(still.newest_frame_outliers, 0);
  EXPECT_LT(still.grasp_error_mm, 0.1);
  EXPECT_EQ(still.final_status, Status::ok);
  const ArmModel arm;  // the recorded motion is in the robot base: the target where it starts
  const Pose<double> w_T_target =
      arm.arm.forward(arm.q0) * arm.flange_T_sensor * sc.sensor_T_target0;
  const Vec3<double> at = w_T_target.translation(), jumped = at + Vec3<double>(0.01, 0, 0);
  const Eigen::Quaterniond q(w_T_target.linear());
  sc.motion =
      TargetMotion::recorded({{0.0, at, q}, {0.95, at, q}, {0.951, jumped, q}, {2.0, jumped, q}});
  const Metrics m = run<ServoT>(c, sc, 1.0);
  EXPECT_EQ(m.newest_frame_outliers, 8);  // every image point of the newest frame
  EXPECT_GT(m.grasp_error_mm, 9.0);       // the servo did not follow the jump
  EXPECT_LT(m.pose_offset_mm, sc.pose_check_mm);
  EXPECT_EQ(m.final_status, Status::not_converged);
  RecordProperty("grasp_error_mm", std::to_string(m.grasp_error_mm));
  RecordProperty("pose_offset_mm", std::to_string(m.pose_offset_mm));
}

// The seen speed is a least-squares line through the last window's places: 30 Hz samples of a
// point moving at 100 mm/s along x and 0.5 mm of alternating error give 100 mm/s within the
// error's slope; after a turn back at 40 mm/s the newest window says 40, the fastest still 100.
TEST(ClosedLoop, TheSeenSpeedIsTheSlopeOfTheNewestWindow) {
  sim::detail::SeenSpeed speed(0.3);
  EXPECT_FALSE(speed.measured());
  speed.add(0.0, Vec3<double>::Zero());
  speed.add(1.0 / 30, Vec3<double>(100.0 / 30, 0, 0));
  EXPECT_FALSE(speed.measured());  // two places, a tenth of the window: no line yet
  double x = 100.0 / 30;
  int k = 2;
  for (; k <= 60; ++k) {
    x += 100.0 / 30;
    speed.add(k / 30.0, Vec3<double>(x + (k % 2 ? 0.5 : -0.5), 0, 0));
  }
  ASSERT_TRUE(speed.measured());
  EXPECT_NEAR(speed.now(), 100, 5);
  for (; k <= 90; ++k) {
    x -= 40.0 / 30;
    speed.add(k / 30.0, Vec3<double>(x, 0, 0));
  }
  EXPECT_NEAR(speed.now(), 40, 1e-9);
  EXPECT_NEAR(speed.max(), 100, 5);
}

// One point hidden for 1 s at 30 Hz: about 30 frames with a lost point; half the frames
// dropped: the count within a binomial 5σ of half.
TEST(ClosedLoop, OcclusionAndDroppedFramesAreCounted) {
  Scenario sc = fixed_scenario();
  sc.duration = 4;
  CameraModel cam;
  cam.occluded_point = 2;
  cam.occlusion_from = 1.0;
  cam.occlusion_to = 2.0;
  const Metrics occ = run<Stereo4>(verged_config(), sc, 1.0, cam);
  EXPECT_GE(occ.lost_point_frames, 29);
  EXPECT_LE(occ.lost_point_frames, 31);
  EXPECT_EQ(occ.dropped_frames, 0);
  CameraModel drop;
  drop.drop_probability = 0.5;
  drop.latency = 1.0 / 30;
  drop.latency_jitter = 1.0 / 60;
  const Metrics d = run<Stereo4>(verged_config(), sc, 1.0, drop);
  const double frames = 4 * 30 + 1, sd = std::sqrt(frames * 0.25);
  EXPECT_NEAR(d.dropped_frames, frames / 2, 5 * sd);
  EXPECT_LT(d.grasp_error_mm, 5.0);  // a fixed target is still reached
  drop.drop_probability = 1.0;
  EXPECT_THROW(run<Stereo4>(verged_config(), sc, 1.0, drop), std::invalid_argument);
}

// A recorded motion gives the target's pose in the base: the same pose as the fixed
// scenario's start, recorded, gives the same run; moved 1 cm along the base's y, the sensor
// follows it to the grasp pose.
TEST(ClosedLoop, RecordedMotionPlacesTheTargetInTheBase) {
  Scenario sc = fixed_scenario();
  sc.duration = 12;
  const ArmModel arm;
  const Pose<double> w_T_t = arm.arm.forward(arm.q0) * arm.flange_T_sensor * sc.sensor_T_target0;
  TargetMotion::Waypoint a, b;
  a.position = b.position = w_T_t.translation();
  a.orientation = b.orientation = Eigen::Quaterniond(w_T_t.linear());
  b.t = 1;
  Scenario rec = sc;
  rec.motion = TargetMotion::recorded({a, b});
  const Metrics fixed = run<Stereo4>(verged_config(), sc, 1.0);
  const Metrics same = run<Stereo4>(verged_config(), rec, 1.0);
  EXPECT_NEAR(same.grasp_error_mm, fixed.grasp_error_mm, 1e-6);
  EXPECT_NEAR(same.convergence_time_s, fixed.convergence_time_s, 1e-9);
  b.position.y() += 0.01;
  rec.motion = TargetMotion::recorded({a, b});
  const Metrics moved = run<Stereo4>(verged_config(), rec, 1.0);
  EXPECT_LT(moved.grasp_error_mm, 1.0);  // it followed the recorded target
}

}  // namespace
