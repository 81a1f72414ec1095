#include <gtest/gtest.h>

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
Metrics run(typename ServoT::Config cfg, const Scenario& sc, double gain) {
  const CameraModel cam;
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

}  // namespace
