// 10 — parallax_vision: the thesis's vision PC (§5.1–5.2) as a process. It plays the
// world too: at 30 Hz it renders both cameras' images of the moving target from the arm's
// joint state that parallax_robot sends it (the controller's measured joints), detects the
// markers (HSV, thesis §5.5) and sends the stereo features over the feature channel, one frame
// after their capture (the one frame of latency of the in-process run). For the report only,
// it also sends the exact pixels of each frame on a truth port (a real lab has no such thing;
// the servo never reads it). At the end it prints the grasp error at the measured joints.
//
//   parallax_vision [--host H] [--feature-port P] [--joint-port P] [--truth-port P] [--seed N]
//                   [--epoch-file F] [--duration S]
//   parallax_vision --reference [--seed N]    the same scene in one process (run_pixel_experiment)
//
// The scene: apps/lab_scene.hpp (§5.6 moving target, verged C270 rig, parallax setting).
#include <cmath>
#include <cstdio>
#include <parallax/io/feature_channel.hpp>
#include <string>

#include "cli.hpp"
#include "lab_scene.hpp"

namespace {

using namespace parallax;

struct Options {
  std::string host = "127.0.0.1", epoch_file;
  int feature_port = 47700, joint_port = 47701, truth_port = 47702;
  int seed = 1;
  double duration = 0;  // 0: the scenario's
  bool reference = false;
};

double grasp_error_mm(const lab::Scene& scene, const thesis::ArmModel::Joints& q, double t) {
  const Pose<double> w_T_s = scene.arm.arm.forward(q) * scene.arm.flange_T_sensor;
  const Pose<double> s_T_target = w_T_s.inverse(Eigen::Isometry) * scene.w_T_target(t);
  return (s_T_target.inverse(Eigen::Isometry).translation() - scene.sc.target_T_grasp.translation())
             .norm() *
         1000;
}

int run_reference(const Options& o) {
  const thesis::PixelRun r = thesis::run_pixel_experiment(
      thesis::Setting::parallax, thesis::Task::moving, thesis::Camera::verged,
      thesis::Predictor::ekf, thesis::Feed::pixels, static_cast<unsigned>(o.seed));
  const thesis::Metrics& m = r.run.metrics;
  std::printf(
      "parallax_vision (in-process reference, seed %d): grasp error %.2f mm (%s); max tracking "
      "error "
      "after 0.5 s %.2f px; rms %.2f px; first within 5 px at %.2f s\n",
      o.seed, m.grasp_error_mm, m.grasped ? "grasped" : "NOT grasped",
      m.max_tracking_error_after_start_px, m.rms_tracking_error_px, m.convergence_time_s);
  return 0;
}

int run_vision(const Options& o) {
  const lab::Scene scene(static_cast<unsigned>(o.seed));
  const double duration = o.duration > 0 ? o.duration : scene.sc.duration;
  thesis::RenderConfig render = scene.px.render;
  render.seed = static_cast<unsigned>(o.seed);
  vision::DetectorConfig detector;
  detector.method = scene.px.method;
  thesis::PixelFrontEnd front_end(
      scene.cam.camera, thesis::square_markers(scene.px.target_side, scene.px.marker_radius),
      render, detector);
  io::UdpSocket joints_in = io::UdpSocket::bind(o.host, static_cast<std::uint16_t>(o.joint_port));
  io::FeatureSender out(o.host, static_cast<std::uint16_t>(o.feature_port));
  io::FeatureSender truth(o.host, static_cast<std::uint16_t>(o.truth_port));
  const std::int64_t epoch = lab::world_epoch_ns(o.epoch_file, 500'000'000);
  thesis::ArmModel::Joints q = scene.arm.q0;
  bool have_joints = false;
  long frames = 0, joint_packets = 0, lost_points = 0;
  io::framed::StereoPixels held, held_truth;
  bool holding = false;
  io::PeriodicLoop loop(static_cast<std::int64_t>(std::llround(1e9 / scene.cam.frame_rate)));
  // Start on the world's frame grid: frame k at epoch + k / 30 s.
  while (io::monotonic_ns() < epoch - loop.period_ns() && !cli::stop_requested()) {
    timespec ts{0, 10'000'000};
    nanosleep(&ts, nullptr);
  }
  std::printf("parallax_vision: rendering at %.0f Hz, seed %d, world time %.2f s\n",
              scene.cam.frame_rate, o.seed, 1e-9 * static_cast<double>(io::monotonic_ns() - epoch));
  std::fflush(stdout);
  loop.start();
  double t = 0;
  std::uint8_t buf[io::framed::kMaxPacketSize];
  while (!cli::stop_requested()) {
    const std::int64_t now = loop.wait();
    t = 1e-9 * static_cast<double>(now - epoch);
    if (t > duration) break;
    if (holding) {  // the frame captured one period ago: one frame of latency
      (void)out.send(held, now);
      (void)truth.send(held_truth, now);
      holding = false;
    }
    for (;;) {  // the newest measured joints
      std::size_t n = 0;
      if (joints_in.receive(buf, sizeof buf, &n, 0) != io::IoStatus::ok) break;
      io::framed::JointCommand j;
      if (io::framed::decode(buf, n, j) == io::WireStatus::ok && j.count == 6) {
        for (int i = 0; i < 6; ++i) q(i) = j.q[static_cast<std::size_t>(i)];
        have_joints = true;
        ++joint_packets;
      }
    }
    if (t < 0) continue;  // before world time 0
    const Pose<double> w_T_s = scene.arm.arm.forward(q) * scene.arm.flange_T_sensor;
    const Pose<double> s_T_target = w_T_s.inverse(Eigen::Isometry) * scene.w_T_target(t);
    const Pose<double> c_T_t[2] = {scene.true_rig.left_T_sensor * s_T_target,
                                   scene.true_rig.right_T_sensor * s_T_target};
    double px[16];
    bool found[8];
    front_end.measure(t, c_T_t, 2, 4, px, found);
    Eigen::Matrix<double, 16, 1> exact;
    std::array<bool, 8> visible;
    sim::detail::view<16, true>(scene.cam, scene.true_rig, s_T_target, scene.sc.target_points,
                                exact, visible);
    held = {};
    held_truth = {};
    held.count = held_truth.count = 4;
    held.capture_ns = held_truth.capture_ns = static_cast<std::uint64_t>(now);
    for (std::size_t i = 0; i < 4; ++i) {
      for (std::size_t c = 0; c < 4; ++c) {
        const double v = px[4 * i + c];
        held.px[i][c] = std::isfinite(v) ? v : 0.0;
        held_truth.px[i][c] = std::isfinite(exact(static_cast<int>(4 * i + c)))
                                  ? exact(static_cast<int>(4 * i + c))
                                  : 0.0;
      }
      held.left_valid[i] = found[2 * i] && std::isfinite(px[4 * i]) && std::isfinite(px[4 * i + 1]);
      held.right_valid[i] =
          found[2 * i + 1] && std::isfinite(px[4 * i + 2]) && std::isfinite(px[4 * i + 3]);
      held_truth.left_valid[i] = visible[2 * i];
      held_truth.right_valid[i] = visible[2 * i + 1];
      lost_points += !held.left_valid[i] + !held.right_valid[i];
    }
    holding = true;
    ++frames;
  }
  const double err = grasp_error_mm(scene, q, std::min(t, duration));
  const bool grasped = have_joints && err < scene.sc.grasp_tolerance_mm;
  const thesis::FrontEndStats& fs = front_end.stats();
  std::printf(
      "parallax_vision: %ld frames rendered and detected (%ld image points not found, detection "
      "error "
      "mean %.3f px), %ld joint states received\n",
      frames, lost_points, fs.mean_error_px, joint_packets);
  std::printf(
      "parallax_vision: at t = %.2f s the measured joints put the sensor %.2f mm from the grasp "
      "pose: %s\n",
      std::min(t, duration), err, grasped ? "grasped" : "NOT grasped");
  return cli::exit_code(0);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_vision",
      "[--host H] [--feature-port P] [--joint-port P] [--truth-port P] [--seed N] [--epoch-file "
      "F]\n"
      "       [--duration S] | --reference [--seed N]",
      "The vision PC of the thesis's two-PC system: renders the §5.6 moving target at 30 Hz\n"
      "from the joint state it is sent, detects the markers and sends the features to\n"
      "parallax_robot. --reference runs the same scene in one process instead.");
  cli.text("--host", &o.host, "H", "parallax_robot's address (and this process's)");
  cli.integer("--feature-port", &o.feature_port, "[1, 65535]",
              "UDP port parallax_robot reads features on");
  cli.integer("--joint-port", &o.joint_port, "[1, 65535]",
              "UDP port this process reads the joint state on");
  cli.integer("--truth-port", &o.truth_port, "[1, 65535]",
              "UDP port of the exact pixels, for the report");
  cli.integer("--seed", &o.seed, "[1, 1000000]", "the target's motion and the image noise");
  cli.text("--epoch-file", &o.epoch_file, "F", "world time 0, shared with a restarted process");
  cli.number("--duration", &o.duration, "[0, 600]", "s",
             "world time to run to (0: the scenario's 15 s)");
  cli.flag("--reference", &o.reference,
           "run the in-process simulation of the same scene and print it");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  cli::install_stop_signals();
  try {
    return o.reference ? run_reference(o) : run_vision(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_vision: %s\n", e.what());
    return 1;
  }
}
