// Stereo image points against the triangulated 3-D point feature (Cervera, Berry & Martinet's
// 2-D vs 3-D stereo comparison) in the closed-loop simulator on the DENSO arm: a fixed and a
// moving target, a parallel and a verged rig, 20 seeds each. A seed draws the start pose
// (distance, lateral offset, yaw) and the 1 px pixel noise. The table it prints is the one in
// docs/extending.md; the assertions are what every run must do (grasp a fixed target, never
// leave the joint limits), and the counts are printed, not ranked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <random>
#include <vector>

#include "parallax/predict/kalman.hpp"
#include "parallax/servo/stereo_point_3d.hpp"
#include "parallax/sim/closed_loop.hpp"

namespace {

using namespace parallax;
using namespace parallax::sim;

constexpr int kSeeds = 20;

Scenario scenario(unsigned seed, bool moving) {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.05, 0.05, 0.05, -0.05, -0.05, -0.05, 0.05, 0.05, 0, 0, 0, 0;
  sc.sensor_T_target0.linear() = (Eigen::AngleAxisd(0.2 * u(gen), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.05 * u(gen), Eigen::Vector3d::UnitX()))
                                     .toRotationMatrix();
  sc.sensor_T_target0.translation() =
      Eigen::Vector3d(0.015 * u(gen), 0.015 * u(gen), 0.4 + 0.03 * u(gen));
  sc.target_T_grasp.translation() = Eigen::Vector3d(0, 0, -0.25);
  sc.duration = 15;
  if (moving) {  // the thesis's sinusoid at its 2 cm/s, across the view (§4.2.2)
    const ArmModel arm;
    const Mat3<double> w_R_s = (arm.arm.forward(arm.q0) * arm.flange_T_sensor).linear();
    sc.motion = TargetMotion::sinusoid(Vec3<double>::Zero(), 0.02, w_R_s.col(0), w_R_s.col(1), 0.01,
                                       0.10, sc.duration + 1);
  }
  return sc;
}

using Kf = predict::KalmanFilter<predict::ConstantVelocity<double>>;
using Pred = predict::Bank<Kf>;

Pred predictor(double f) {
  Pred b;
  b.model = predict::ConstantVelocity<double>(100.0 / f);  // σ_a = 100 px/s², normalized
  b.config.measurement_sigma = 1.0 / f;                    // the 1 px noise
  b.config.initial_variance = 100.0 / (f * f);
  return b;
}

template <class Feature>
Metrics run(const StereoRig<double>& rig, unsigned seed, bool moving) {
  using ServoT = servo::Servo<Feature, depth::Triangulated, interaction::Current, Pred,
                              control::PredictorFeedForward, pinv::DampedLeastSquares>;
  CameraModel cam;
  cam.noise_px = 1.0;
  cam.seed = seed;
  cam.latency = 1.0 / 30;  // one frame
  const Scenario sc = scenario(seed, moving);
  typename ServoT::Config c;
  c.features.rig = rig;
  c.predictor = predictor(cam.camera.fx);
  c.law.gain = control::Gain::constant(1.0);
  c.desired = desired_features<ServoT>(c, cam, sc);
  ServoT servo(c);
  return run_closed_loop(servo, cam, ArmModel(), sc);
}

struct Row {
  int grasped = 0;
  std::vector<double> grasp_mm, converge_s, track_px;
  bool all_within_limits = true;
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? NAN : v[v.size() / 2];
}

template <class Feature>
Row sweep(const StereoRig<double>& rig, bool moving) {
  Row r;
  for (unsigned seed = 1; seed <= kSeeds; ++seed) {
    const Metrics m = run<Feature>(rig, seed, moving);
    r.grasped += m.grasped ? 1 : 0;
    r.grasp_mm.push_back(m.grasp_error_mm);
    r.converge_s.push_back(m.convergence_time_s);
    r.track_px.push_back(m.max_tracking_error_after_start_px);
    r.all_within_limits = r.all_within_limits && m.limits_respected;
  }
  return r;
}

TEST(FeatureCompare, ImagePointsAndThreeDPointsOverTwentySeeds) {
  const StereoRig<double> rigs[2] = {StereoRig<double>::parallel(0.08),
                                     StereoRig<double>::verged(0.11, 30 * M_PI / 180)};
  const char* rig_names[2] = {"parallel", "verged"};
  std::printf(
      "rig       target  feature       grasped  grasp_mm_median  converge_s_median  "
      "track_px_median\n");
  for (int k = 0; k < 2; ++k) {
    for (bool moving : {false, true}) {
      const Row image = sweep<servo::StereoPoints<double, 4>>(rigs[k], moving);
      const Row point = sweep<servo::StereoPoints3D<double, 4>>(rigs[k], moving);
      for (const auto& [name, r] : {std::pair<const char*, const Row&>{"image points", image},
                                    std::pair<const char*, const Row&>{"3-D points", point}}) {
        std::printf("%-9s %-7s %-13s %2d/%-2d    %15.2f  %17.2f  %15.2f\n", rig_names[k],
                    moving ? "moving" : "fixed", name, r.grasped, kSeeds, median(r.grasp_mm),
                    median(r.converge_s), median(r.track_px));
        EXPECT_TRUE(r.all_within_limits) << rig_names[k] << " " << name;
        if (!moving) {
          EXPECT_EQ(r.grasped, kSeeds) << rig_names[k] << " " << name;
        }
      }
    }
  }
}

}  // namespace
