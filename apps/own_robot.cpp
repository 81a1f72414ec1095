// 08 — your own cameras and robot (docs/own_robot.md): load a stereo calibration
// written by OpenCV, the hand–eye pose, and the arm from its URDF, then servo the arm onto a
// target in the simulator, with the loaded rig on the loaded arm:
//   parallax_own_robot --stereo FILE.yml --hand-eye FILE.yaml --urdf FILE.urdf --base LINK
//                      --tip LINK --q0 Q1,Q2,... [--moving] [--duration S]
// The arm may have 6 or 7 joints (fixed at compile time: the servo's fast path); a file or
// option that is wrong exits 1 or 2 with a message naming it. Prints the result and exits 0
// when the sensor reached the grasp pose (within 5 mm).
#include <cstdio>
#include <parallax/calib/files.hpp>
#include <parallax/parallax.hpp>
#include <parallax/robot/urdf.hpp>
#include <parallax/sim/closed_loop.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"

namespace {

using namespace parallax;

struct Options {
  std::string stereo, hand_eye, urdf, base, tip, q0;
  bool moving = false;
  double duration = 12;
};

/// "a,b,c" → numbers; false on anything else.
bool parse_list(const std::string& text, std::vector<double>& out) {
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) return false;
    out.push_back(v);
  }
  return !out.empty();
}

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

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_own_robot",
      "--stereo FILE.yml --hand-eye FILE.yaml --urdf FILE.urdf --base LINK --tip LINK --q0 "
      "Q1,Q2,... "
      "[--moving] [--duration S]",
      "Loads an OpenCV stereo calibration, a hand-eye pose and an arm from its URDF (6 or 7\n"
      "joints), and servos the arm onto a 4-point target in the simulator. Exits 0 if it grasps.");
  cli.text("--stereo", &o.stereo, "FILE.yml", "OpenCV stereo calibration (K1 D1 K2 D2 R T)");
  cli.text("--hand-eye", &o.hand_eye, "FILE.yaml", "flange_T_sensor (docs/calibration.md)");
  cli.text("--urdf", &o.urdf, "FILE.urdf", "the arm");
  cli.text("--base", &o.base, "LINK", "the URDF's base link");
  cli.text("--tip", &o.tip, "LINK", "the URDF's tip link (the flange the hand-eye pose is on)");
  cli.text("--q0", &o.q0, "Q1,Q2,...", "the start joints [rad or m], one per joint");
  cli.flag("--moving", &o.moving, "the target moves at 1 cm/s (else it stands still)");
  cli.number("--duration", &o.duration, "(1, 120]", "s", "run length");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  for (const auto& [value, name] : {std::pair{&o.stereo, "--stereo"},
                                    {&o.hand_eye, "--hand-eye"},
                                    {&o.urdf, "--urdf"},
                                    {&o.base, "--base"},
                                    {&o.tip, "--tip"},
                                    {&o.q0, "--q0"}})
    if (value->empty()) {
      std::fprintf(stderr, "parallax_own_robot: %s is required (--help)\n", name);
      return 2;
    }
  std::vector<double> q0;
  if (!parse_list(o.q0, q0)) {
    std::fprintf(stderr, "parallax_own_robot: --q0 must be a comma-separated list of numbers\n");
    return 2;
  }
  try {
    const calib::StereoCalibration pair = calib::load_stereo(o.stereo);
    const Pose<double> flange_T_sensor = calib::load_hand_eye(o.hand_eye);
    const robot::UrdfChain chain = robot::load_urdf(o.urdf, o.base, o.tip);
    std::printf(
        "loaded: rig baseline %.4f m, left fx %.1f px, %d x %d; hand-eye t = (%.3f, %.3f, %.3f) m; "
        "%d joints from %s to %s\n",
        pair.rig.baseline(), pair.left.fx, pair.left.width, pair.left.height,
        flange_T_sensor.translation().x(), flange_T_sensor.translation().y(),
        flange_T_sensor.translation().z(), chain.joints(), o.base.c_str(), o.tip.c_str());
    if (static_cast<int>(q0.size()) != chain.joints()) {
      std::fprintf(stderr, "parallax_own_robot: --q0 has %zu values, the arm %d joints\n",
                   q0.size(), chain.joints());
      return 2;
    }
    switch (chain.joints()) {
      case 6:
        return run_servo<6>(o, pair, flange_T_sensor, chain, q0);
      case 7:
        return run_servo<7>(o, pair, flange_T_sensor, chain, q0);
      default:
        std::fprintf(stderr,
                     "parallax_own_robot: this example is built for 6 or 7 joints, the arm has %d "
                     "(add a case to its switch)\n",
                     chain.joints());
        return 1;
    }
  } catch (const calib::FileError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const robot::UrdfError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "parallax_own_robot: %s\n", e.what());
    return 1;
  }
}
