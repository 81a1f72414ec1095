// The servo half of parallax_own_robot (own_robot.hpp): a stereo PI servo on the loaded rig
// and arm, in the simulator.
#include <cstdio>
#include <parallax/control/law.hpp>
#include <parallax/depth/triangulation.hpp>
#include <parallax/predict/feature_bank.hpp>
#include <parallax/servo/image_points.hpp>
#include <parallax/sim/closed_loop.hpp>

#include "own_robot.hpp"

namespace own_robot {
namespace {

using namespace parallax;

/// The task: a 6 cm square of 4 points 0.45 m ahead of the sensor, turned 0.25 rad; the grasp
/// pose 0.25 m in front of it; optionally moving at 1 cm/s in the base's x–y plane.
sim::Scenario task(const Options& o) {
  sim::Scenario sc;
  sc.target_points.resize(3, 4);
  sc.target_points << -0.03, 0.03, -0.03, 0.03, -0.03, -0.03, 0.03, 0.03, 0, 0, 0, 0;
  sc.sensor_T_target0 = Pose<double>::Identity();
  sc.sensor_T_target0.linear() = Eigen::AngleAxisd(0.25, Vec3<double>::UnitZ()).toRotationMatrix();
  sc.sensor_T_target0.translation() = Vec3<double>(0.02, -0.015, 0.45);
  sc.target_T_grasp = Pose<double>::Identity();
  sc.target_T_grasp.translation() = Vec3<double>(0, 0, -0.25);
  sc.duration = o.duration;
  if (o.moving)
    sc.motion =
        sim::TargetMotion::constant_velocity(Vec3<double>::Zero(), Vec3<double>(0.007, 0.007, 0));
  return sc;
}

/// Servo the N-joint arm: a stereo servo on the loaded rig (PI law), the simulated cameras
/// the loaded left camera's intrinsics.
template <int N>
int run_servo(const Options& o, const calib::StereoCalibration& pair,
              const Pose<double>& flange_T_sensor, const robot::UrdfChain& chain,
              const std::vector<double>& q0) {
  using ServoT = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated,
                              interaction::Current, predict::None, control::ProportionalIntegral>;
  sim::ArmModelOf<robot::FixedUrdfChain<N>> arm{robot::fixed_size<N>(chain)};
  arm.flange_T_sensor = flange_T_sensor;
  for (int i = 0; i < N; ++i) arm.q0(i) = q0[static_cast<std::size_t>(i)];
  if (!arm.arm.within_limits(arm.q0)) {
    std::fprintf(stderr, "parallax_own_robot: --q0 is outside the URDF's joint limits\n");
    return 2;
  }
  sim::CameraModel cam;
  cam.camera = pair.left;  // the simulator's cameras: one model for both
  ServoT::Config cfg;
  cfg.features.rig = pair.rig;
  cfg.law.gain = control::Gain::constant(2.0);
  cfg.law.integral_gain = 2.0;
  const sim::Scenario sc = task(o);
  cfg.desired = sim::desired_features<ServoT>(cfg, cam, sc);
  ServoT servo(cfg);
  const sim::Metrics m = sim::run_closed_loop(servo, cam, arm, sc);
  std::printf(
      "%d-joint arm, %s target: first within 5 px at %.2f s, grasp error %.2f mm (%s), "
      "joint limits %s, %d frame(s) with a point out of view\n",
      N, o.moving ? "moving (1 cm/s)" : "fixed", m.convergence_time_s, m.grasp_error_mm,
      m.grasped ? "grasped" : "not grasped", m.limits_respected ? "respected" : "VIOLATED",
      m.lost_point_frames);
  return m.grasped ? 0 : 1;
}

}  // namespace

int run(const Options& o, const calib::StereoCalibration& pair, const Pose<double>& flange_T_sensor,
        const robot::UrdfChain& chain, const std::vector<double>& q0) {
  switch (chain.joints()) {
    case 6:
      return run_servo<6>(o, pair, flange_T_sensor, chain, q0);
    case 7:
      return run_servo<7>(o, pair, flange_T_sensor, chain, q0);
    default:
      std::fprintf(stderr,
                   "parallax_own_robot: this example is built for 6 or 7 joints, the arm has %d "
                   "(add a case to the switch in apps/own_robot_servo.cpp)\n",
                   chain.joints());
      return 1;
  }
}

}  // namespace own_robot
