// 02 — a feature other than image points: the same stereo rig servoed on the triangulated 3-D
// points (servo::StereoPoints3D, s = P in the sensor frame, L = [−I₃ [P]ₓ]) instead of their
// image points. The cameras still deliver image points; only the feature type changes.
#include <cstdio>
#include <cstring>
#include <parallax/parallax.hpp>

int main(int argc, char** argv) {
  if (argc > 1) {  // a teaching program: no options
    const bool help = std::strcmp(argv[1], "--help") == 0;
    std::fprintf(help ? stdout : stderr, "%s",
                 help ? "usage: parallax_point_3d\nServos a verged stereo rig on the "
                        "triangulated 3-D points of a target; prints the error [m].\n"
                      : "parallax_point_3d takes no arguments (--help)\n");
    return help ? 0 : 2;
  }
  using namespace parallax;
  using Servo = servo::Servo<servo::StereoPoints3D<double, 4>, depth::Triangulated>;
  Servo::Config cfg;
  cfg.features.rig = StereoRig<double>::verged(0.11, 0.3);  // baseline [m], toe-in [rad]
  cfg.law.gain = control::Gain::constant(2.0);              // λ [1/s]
  Eigen::Matrix<double, 3, 4> p;                            // a 6 cm square in {S} [m]
  p << -0.03, 0.03, 0.03, -0.03, -0.03, -0.03, 0.03, 0.03, 0.40, 0.40, 0.40, 0.40;
  for (int i = 0; i < 4; ++i) cfg.desired.segment<3>(3 * i) = p.col(i);  // s*: the points at goal
  Servo::Measurement m;  // what the cameras see: [x_l, y_l, x_r, y_r] per point, normalized
  auto see = [&](const Eigen::Matrix<double, 3, 4>& pts) {
    return cfg.features.rig.project(Points<double, 4>(pts), m);
  };
  const Pose<double> start(Eigen::AngleAxisd(0.2, Vec3<double>::UnitZ()) *
                           Eigen::Translation3d(0.02, 0.01, -0.1));
  p = start * p;  // the servo starts from a moved pose
  Servo servo(cfg);
  const double dt = 0.01;
  for (int k = 0; k <= 500; ++k) {
    if (see(p) != Status::ok) return 1;
    servo.observe(k * dt, m);
    Twist<double> v;
    if (servo.update(k * dt, v) != Status::ok) return 1;
    p = twist_exp(v, dt).inverse() * p;  // the rig moved by v for dt
    if (k % 100 == 0)
      std::printf("t = %.1f s  |P - P*| = %.2e m\n", k * dt, servo.state().error.norm());
  }
  return servo.state().error.norm() < 1e-5 ? 0 : 1;
}
