// 06 — parallax_feature_loop: the thesis's two-PC set-up (§5.1) as two processes on one host.
//
//   --role vision  plays the vision PC and the world: it receives the arm's joint positions
//                  (framed joint commands), renders the simulated parallel rig's view of the
//                  §4.2.1 target at 30 Hz (1 px noise, integer pixels) and sends each stereo
//                  feature set over UDP (framed, type 2) with its capture time;
//   --role robot   plays the robot PC: it reads the features from UDP (FeatureReceiver: stale,
//                  duplicate, reordered and malformed packets rejected), runs the stereo servo
//                  (P law, λ = 1), maps the twist to DENSO joint velocities and streams the
//                  joint positions back at 125 Hz through the JointCommandWriter.
//
// Start the robot first, then the vision side (both default to 127.0.0.1):
//   parallax_feature_loop --role robot  --feature-port 47620 --joint-port 47621 --duration 12 &
//   parallax_feature_loop --role vision --feature-port 47620 --joint-port 47621 --duration 12
// The robot side prints what it received and rejected and the final feature error; it exits
// 0 when the servo converged (every feature within 5 px of s*).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <parallax/camera/features.hpp>
#include <parallax/io/feature_channel.hpp>
#include <parallax/io/joint_command_writer.hpp>
#include <random>
#include <string>
#include <thread>

#include "cli.hpp"
#include "thesis/scenarios.hpp"

namespace {

using namespace parallax;
using Clock = std::chrono::steady_clock;

struct Options {
  std::string role, host = "127.0.0.1";
  int feature_port = 47620, joint_port = 47621;
  double duration = 12;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

/// What both sides know of the scene: the §4.2.1 fixed target with the parallel rig.
struct Scene {
  thesis::ThesisSetup setup;
  thesis::CameraModel cam;
  thesis::ArmModel arm;
  thesis::Scenario sc;
  StereoRig<double> rig;
  Scene()
      : sc(thesis::thesis_fixed_scenario(thesis::Camera::parallel, setup, cam)),
        rig(thesis::rig_for(thesis::Camera::parallel, setup)) {}
};

using StereoServo = servo::Servo<servo::StereoPoints<double, 4>, depth::Triangulated>;

int run_vision(const Options& o) {
  const Scene scene;
  io::UdpSocket joints_in = io::UdpSocket::bind(o.host, static_cast<std::uint16_t>(o.joint_port));
  io::FeatureSender out(o.host, static_cast<std::uint16_t>(o.feature_port));
  const auto& arm = scene.arm.arm;
  const Pose<double> w_T_target =
      arm.forward(scene.arm.q0) * scene.arm.flange_T_sensor * scene.sc.sensor_T_target0;
  Eigen::Matrix<double, 6, 1> q = scene.arm.q0;
  std::mt19937_64 gen(1);
  std::normal_distribution<double> noise(0.0, 1.0);
  const auto start = Clock::now();
  long frames = 0, joint_packets = 0;
  std::uint8_t buf[io::framed::kMaxPacketSize];
  for (long k = 0;; ++k) {
    const auto due = start + std::chrono::microseconds(static_cast<long>(1e6 * k / 30.0));
    if (due - start > std::chrono::duration<double>(o.duration) || cli::stop_requested()) break;
    std::this_thread::sleep_until(due);
    for (;;) {  // the newest joint positions
      std::size_t n = 0;
      if (joints_in.receive(buf, sizeof buf, &n, 0) != io::IoStatus::ok) break;
      io::framed::JointCommand j;
      if (io::framed::decode(buf, n, j) == io::WireStatus::ok && j.count == 6) {
        for (int i = 0; i < 6; ++i) q(i) = j.q[static_cast<std::size_t>(i)];
        ++joint_packets;
      }
    }
    const Pose<double> s_T_target =
        (arm.forward(q) * scene.arm.flange_T_sensor).inverse(Eigen::Isometry) * w_T_target;
    Eigen::Matrix<double, 16, 1> px;
    std::array<bool, 8> visible;
    sim::detail::view<16, true>(scene.cam, scene.rig, s_T_target, scene.sc.target_points, px,
                                visible);
    io::framed::StereoPixels f;
    f.count = 4;
    f.capture_ns = static_cast<std::uint64_t>(now_ns());
    for (int i = 0; i < 4; ++i) {
      for (int c = 0; c < 4; ++c) {
        const double v = std::round(px(4 * i + c) + noise(gen));
        f.px[static_cast<std::size_t>(i)][static_cast<std::size_t>(c)] = std::isfinite(v) ? v : 0.0;
      }
      f.left_valid[static_cast<std::size_t>(i)] = visible[static_cast<std::size_t>(2 * i)];
      f.right_valid[static_cast<std::size_t>(i)] = visible[static_cast<std::size_t>(2 * i + 1)];
    }
    if (out.send(f, now_ns()) == io::IoStatus::ok) ++frames;
  }
  std::printf("parallax_feature_loop (vision): sent %ld feature sets, received %ld joint packets\n",
              frames, joint_packets);
  return cli::exit_code(0);
}

int run_robot(const Options& o) {
  const Scene scene;
  StereoServo::Config cfg;
  cfg.features.rig = scene.rig;
  cfg.law.gain = control::Gain::constant(1.0);
  cfg.desired = thesis::desired_features<StereoServo>(cfg, scene.cam, scene.sc);
  cfg.min_points = 3;
  StereoServo servo(cfg);
  io::FeatureReceiver in(o.host, static_cast<std::uint16_t>(o.feature_port), 100'000'000);
  const auto& arm = scene.arm.arm;
  io::JointCommandWriter::Config wc;
  wc.limits = {arm.lower(), arm.upper(), arm.max_velocity(), scene.arm.max_acceleration};
  io::JointCommandWriter writer(
      wc, scene.arm.q0, io::UdpSocket::connect(o.host, static_cast<std::uint16_t>(o.joint_port)));
  const pinv::DampedLeastSquares dls(1e-2, 2e-2);
  Eigen::Matrix<double, 6, 1> qd = Eigen::Matrix<double, 6, 1>::Zero();
  const auto start = Clock::now();
  long ok_cycles = 0, stopped_cycles = 0;
  double error_px = INFINITY;
  const Eigen::Matrix<double, 16, 1> desired_px =
      sim::detail::to_pixels<16>(scene.cam, cfg.desired);
  for (long k = 0;; ++k) {
    const auto due = start + std::chrono::microseconds(8000 * k);
    if (due - start > std::chrono::duration<double>(o.duration) || cli::stop_requested()) break;
    std::this_thread::sleep_until(due);
    const std::int64_t t_ns = now_ns();
    const double t = 1e-9 * static_cast<double>(t_ns);
    if (in.poll(0, t_ns) > 0) {
      const io::framed::StereoPixels& f = in.latest();
      Eigen::Matrix<double, 16, 1> px;  // [u_l, v_l, u_r, v_r] per point, for the error report
      PixelPoints<double, 4> left_px, right_px;
      for (int i = 0; i < 4; ++i) {
        const auto& p = f.px[static_cast<std::size_t>(i)];
        for (int c = 0; c < 4; ++c) px(4 * i + c) = p[static_cast<std::size_t>(c)];
        left_px.col(i) << p[0], p[1];
        right_px.col(i) << p[2], p[3];
      }
      // Pixels → the servo's features and mask through the camera models; an image point
      // counts only if the vision PC saw it and it converts.
      StereoServo::FeatureVector s;
      StereoServo::Mask valid;
      (void)parallax::stereo_features(scene.cam.camera, scene.cam.camera, left_px, right_px, s,
                                      valid);
      for (int i = 0; i < 4; ++i) {
        valid[static_cast<std::size_t>(2 * i)] =
            valid[static_cast<std::size_t>(2 * i)] && f.left_valid[static_cast<std::size_t>(i)];
        valid[static_cast<std::size_t>(2 * i + 1)] = valid[static_cast<std::size_t>(2 * i + 1)] &&
                                                     f.right_valid[static_cast<std::size_t>(i)];
      }
      (void)servo.observe(1e-9 * static_cast<double>(f.capture_ns), s, valid);
      error_px = (px - desired_px).cwiseAbs().maxCoeff();
    }
    Twist<double> v;
    const Status st = servo.update(t, v);  // stale_input until features come, or if they stop
    (st == Status::ok ? ok_cycles : stopped_cycles)++;
    (void)robot::twist_to_joints(arm, writer.position(), scene.arm.flange_T_sensor, v, dls, qd);
    writer.command_velocity(qd, t_ns);
    (void)writer.tick(t_ns);
    (void)servo.set_executed_twist(v);
  }
  std::printf(
      "parallax_feature_loop (robot): accepted %ld feature sets; rejected %ld late, %ld "
      "duplicate, %ld reordered, %ld malformed; servo ok %ld cycles, stopped %ld; sent %ld "
      "joint packets\n",
      in.accepted(), in.rejected(io::Rejection::late), in.rejected(io::Rejection::duplicate),
      in.rejected(io::Rejection::reordered), in.rejected(io::Rejection::malformed), ok_cycles,
      stopped_cycles, writer.stats().sent);
  const bool converged = error_px < 5.0;
  std::printf("parallax_feature_loop (robot): final max feature error %.2f px: %s\n", error_px,
              converged ? "converged" : "NOT converged");
  return cli::exit_code(converged ? 0 : 1);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_feature_loop",
      "--role vision|robot [--host H] [--feature-port P] [--joint-port P] [--duration S]",
      "The thesis's two PCs as two processes on one machine: `vision` renders the scene at\n"
      "30 Hz and sends features over UDP; `robot` servos on them at 125 Hz and streams the\n"
      "joints back. Each prints a summary at the end, also after SIGINT/SIGTERM (exit\n"
      "130/143); the robot exits 1 if it did not converge.");
  cli.choice("--role", &o.role, {"vision", "robot"}, "which process this is (required)");
  cli.text("--host", &o.host, "H", "the other process's address");
  cli.integer("--feature-port", &o.feature_port, "[1, 65535]", "UDP port of the features");
  cli.integer("--joint-port", &o.joint_port, "[1, 65535]", "UDP port of the joint state");
  cli.number("--duration", &o.duration, "(0, 600]", "s", "run length");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (o.role.empty()) {
    std::fprintf(stderr,
                 "parallax_feature_loop: --role vision|robot is required (--help for more)\n");
    return 2;
  }
  cli::install_stop_signals();
  try {
    return o.role == "vision" ? run_vision(o) : run_robot(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
