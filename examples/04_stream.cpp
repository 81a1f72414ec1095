// 04 — parallax_stream: the simulated servo loop's DENSO joint commands, streamed over UDP at a
// fixed rate, as a robot PC would stream them to the controller (thesis §5.1).
//
// The thesis §4.2.2 grasp (parallel rig, KF bank, PI law) is simulated first at 1 kHz; its joint
// velocities are then played in real time into a JointCommandWriter, which integrates them from
// the arm's start position within the DENSO limits and sends a packet every period:
//   raw     6 float64 joint positions [rad], little-endian (Simulink UDP Receive / QUARC)
//   framed  Parallax's framed joint command [rad] with sequence number and timestamp
//   bcap    DENSO b-CAP Robot_Execute "slvMove" [deg] (RC8 slave mode; see docs/io.md)
// At the end it prints the rate and the send-time jitter.
//
//   parallax_stream [--host H] [--port P] [--codec raw|framed|bcap] [--rate HZ] [--duration S]
//                   [--bcap-handle N]
#include <parallax/io/joint_command_writer.hpp>
#include "cli.hpp"
#include "thesis/experiments.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace parallax;

struct Options {
  std::string host = "127.0.0.1";
  int port = 5000;
  std::string codec = "framed";
  double rate = 125;
  double duration = 5;
  std::int32_t handle = 0;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli("parallax_stream",
                  "[--host H] [--port P] [--codec raw|framed|bcap] [--rate HZ] [--duration S] [--bcap-handle N]",
                  "Simulates the thesis's 4.2.2 grasp (parallel rig, KF bank, PI law) at 1 kHz, then plays\n"
                  "its joint velocities in real time into a JointCommandWriter that sends a packet every\n"
                  "period; prints the rate and the send-time jitter. 130/143 after SIGINT/SIGTERM.");
  cli.text("--host", &o.host, "H", "controller address");
  cli.integer("--port", &o.port, "[1, 65535]", "controller UDP port");
  cli.choice("--codec", &o.codec, {"raw", "framed", "bcap"}, "wire format");
  cli.number("--rate", &o.rate, "[1, 2000]", "Hz", "packets per second");
  cli.number("--duration", &o.duration, "[0.1, 15]", "s", "how long to stream (the simulated grasp)");
  cli.integer("--bcap-handle", &o.handle, "[-2147483648, 2147483647]",
              "b-CAP robot handle (from Controller_GetRobot)");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  io::Codec codec = io::Codec::framed;
  (void)io::parse_codec(o.codec.c_str(), &codec);
  cli::install_stop_signals();
  // The simulated servo loop: every control cycle kept.
  sim::ThesisSetup setup;
  setup.moving_duration = std::max(1.0, o.duration);
  sim::CameraModel cam;
  cam.noise_px = 1;
  cam.quantize = true;
  const sim::ArmModel arm;
  const sim::ThesisRun run = sim::run_thesis_moving(sim::Camera::parallel, sim::Predictor::kf,
                                                    sim::MovingLaw::integral, setup, {}, cam, arm,
                                                    true, 1);
  std::vector<double> t;
  std::vector<io::JointCommandWriter::Joints> qdot;
  for (std::size_t k = 1; k < run.trace.size(); ++k) {
    const double dt = run.trace[k].t - run.trace[k - 1].t;
    t.push_back(run.trace[k - 1].t);
    qdot.push_back((run.trace[k].q - run.trace[k - 1].q) / dt);
  }
  io::JointCommandWriter::Config cfg;
  cfg.codec = codec;
  cfg.period = 1.0 / o.rate;
  cfg.command_timeout = std::max(0.05, 2 * cfg.period);
  cfg.bcap_handle = o.handle;
  cfg.limits = {arm.arm.lower(), arm.arm.upper(), arm.arm.max_velocity(), arm.max_acceleration};
  try {
    io::JointCommandWriter writer(cfg, arm.q0, io::UdpSocket::connect(o.host, static_cast<std::uint16_t>(o.port)));
    std::printf("parallax_stream: %s to %s:%d at %.0f Hz for %.1f s (simulated grasp: parallel rig, "
                "KF, PI; grasp error %.2f mm)\n",
                io::to_string(codec), o.host.c_str(), o.port, o.rate, o.duration,
                run.metrics.grasp_error_mm);
    const auto period = std::chrono::duration<double>(cfg.period);
    const auto start = std::chrono::steady_clock::now();
    const long ticks = static_cast<long>(o.duration * o.rate);
    std::vector<double> late_us;
    late_us.reserve(static_cast<std::size_t>(ticks));
    std::size_t idx = 0;
    for (long k = 0; k < ticks && !cli::stop_requested(); ++k) {
      const auto due = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * k);
      std::this_thread::sleep_until(due);
      const auto now = std::chrono::steady_clock::now();
      late_us.push_back(std::chrono::duration<double, std::micro>(now - due).count());
      const double ts = static_cast<double>(k) * cfg.period;
      while (idx + 1 < t.size() && t[idx + 1] <= ts) ++idx;
      const std::int64_t now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
      writer.command_velocity(qdot[idx], now_ns);
      const io::TickResult r = writer.tick(now_ns);
      if (r.io != io::IoStatus::ok && writer.stats().send_failures <= 5)
        std::fprintf(stderr, "parallax_stream: send %ld: %s (errno %d: %s)\n", k, io::to_string(r.io),
                     writer.socket().last_errno(), std::strerror(writer.socket().last_errno()));
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (late_us.empty()) late_us.push_back(0);  // stopped before the first tick
    std::sort(late_us.begin(), late_us.end());
    const auto& s = writer.stats();
    const auto q = writer.position();
    std::printf("parallax_stream: sent %ld of %ld packets in %.3f s (%.1f Hz); send-time jitter "
                "(late vs schedule) p50 %.0f us, p99 %.0f us, max %.0f us; %ld limited ticks, "
                "%ld watchdog ticks\n",
                s.sent, s.ticks, elapsed, static_cast<double>(s.ticks) / elapsed,
                late_us[late_us.size() / 2], late_us[late_us.size() * 99 / 100], late_us.back(),
                s.limited_ticks, s.watchdog_ticks);
    std::printf("parallax_stream: last joints [rad] %.4f %.4f %.4f %.4f %.4f %.4f\n", q(0), q(1), q(2),
                q(3), q(4), q(5));
    if (cli::stop_requested()) std::printf("parallax_stream: stopped by signal\n");
    return cli::exit_code(s.send_failures == 0 ? 0 : 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
