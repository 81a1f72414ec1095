// 00 — the shortest path: a 4-point stereo servo stepped to convergence on a simulated
// camera motion. Pixels in (through the camera model), twist out, 20 lines of servo.
#include <cstdio>
#include <cstring>
#include <parallax/parallax.hpp>

int main(int argc, char** argv) {
  if (argc > 1) {  // a teaching program: no options
    const bool help = std::strcmp(argv[1], "--help") == 0;
    std::fprintf(help ? stdout : stderr, "%s",
                 help ? "usage: parallax_servo\nServos a verged stereo rig onto a 4-point "
                        "target; prints the error.\n"
                      : "parallax_servo takes no arguments (--help)\n");
    return help ? 0 : 2;
  }
  using namespace parallax;
  using Servo =
      servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;  // default policies
  const auto cam = PinholeCamera<double>::thesis_simulation();            // both cameras
  Servo::Config cfg;
  cfg.features.rig = StereoRig<double>::verged(0.11, 0.3);  // baseline [m], toe-in [rad]
  cfg.law.gain = control::Gain::constant(2.0);              // λ [1/s]: e decays as exp(−λt)
  Eigen::Matrix<double, 3, 4> p;                            // a 6 cm square in {S} [m]
  p << -0.03, 0.03, 0.03, -0.03, -0.03, -0.03, 0.03, 0.03, 0.40, 0.40, 0.40, 0.40;
  Servo::FeatureVector s;
  Servo::Mask valid;
  auto see = [&](const Eigen::Matrix<double, 3, 4>& pts) {  // the cameras: points → pixels → s
    PixelPoints<double, 4> l, r;
    for (int i = 0; i < 4; ++i) {
      l.col(i) = cam.project(cfg.features.rig.left_T_sensor * Vec3<double>(pts.col(i))).uv;
      r.col(i) = cam.project(cfg.features.rig.right_T_sensor * Vec3<double>(pts.col(i))).uv;
    }
    return stereo_features(cam, cam, l, r, s, valid);
  };
  see(p);
  cfg.desired = s;  // s* seen from here …
  const Pose<double> start(Eigen::AngleAxisd(0.2, Vec3<double>::UnitZ()) *
                           Eigen::Translation3d(0.02, 0.01, -0.1));
  p = start * p;  // … and the servo starts from a moved pose
  Servo servo(cfg);
  const double dt = 0.01;
  for (int k = 0; k <= 500; ++k) {
    see(p);
    servo.observe(k * dt, s, valid);
    Twist<double> v;
    if (servo.update(k * dt, v) != Status::ok) return 1;
    p = twist_exp(v, dt).inverse() * p;  // the rig moved by v for dt
    if (k % 100 == 0) std::printf("t = %.1f s  |e| = %.2e\n", k * dt, servo.state().error.norm());
  }
  return servo.state().error.norm() < 1e-4 ? 0 : 1;
}
