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
#include <parallax/sim/thesis_experiments.hpp>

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
  io::Codec codec = io::Codec::framed;
  double rate = 125;
  double duration = 5;
  long handle = 0;
};

bool number(const char* s, double lo, double hi, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !(v >= lo && v <= hi)) return false;
  *out = v;
  return true;
}

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "parallax_stream: %s needs a value\n", a.c_str());
      return false;
    }
    const char* v = argv[++i];
    double d = 0;
    if (a == "--host") {
      o.host = v;
    } else if (a == "--port") {
      if (!number(v, 1, 65535, &d)) return std::fprintf(stderr, "parallax_stream: --port %s: must be 1…65535\n", v), false;
      o.port = static_cast<int>(d);
    } else if (a == "--codec") {
      if (!io::parse_codec(v, &o.codec))
        return std::fprintf(stderr, "parallax_stream: --codec %s: must be raw, framed or bcap\n", v), false;
    } else if (a == "--rate") {
      if (!number(v, 1, 2000, &o.rate)) return std::fprintf(stderr, "parallax_stream: --rate %s: must be 1…2000 Hz\n", v), false;
    } else if (a == "--duration") {
      if (!number(v, 0.1, 15, &o.duration))
        return std::fprintf(stderr, "parallax_stream: --duration %s: must be 0.1…15 s (the simulated grasp)\n", v), false;
    } else if (a == "--bcap-handle") {
      if (!number(v, -2147483648.0, 2147483647.0, &d)) return std::fprintf(stderr, "parallax_stream: --bcap-handle %s: not an int32\n", v), false;
      o.handle = static_cast<long>(d);
    } else {
      std::fprintf(stderr, "parallax_stream: unknown option %s\n", a.c_str());
      return false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr, "usage: parallax_stream [--host H] [--port P] [--codec raw|framed|bcap] "
                         "[--rate HZ] [--duration S] [--bcap-handle N]\n");
    return 2;
  }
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
  cfg.codec = o.codec;
  cfg.period = 1.0 / o.rate;
  cfg.command_timeout = std::max(0.05, 2 * cfg.period);
  cfg.bcap_handle = static_cast<std::int32_t>(o.handle);
  cfg.limits = {arm.arm.lower(), arm.arm.upper(), arm.arm.max_velocity(), arm.max_acceleration};
  try {
    io::JointCommandWriter writer(cfg, arm.q0, io::UdpSocket::connect(o.host, static_cast<std::uint16_t>(o.port)));
    std::printf("parallax_stream: %s to %s:%d at %.0f Hz for %.1f s (simulated grasp: parallel rig, "
                "KF, PI; grasp error %.2f mm)\n",
                io::to_string(o.codec), o.host.c_str(), o.port, o.rate, o.duration,
                run.metrics.grasp_error_mm);
    const auto period = std::chrono::duration<double>(cfg.period);
    const auto start = std::chrono::steady_clock::now();
    const long ticks = static_cast<long>(o.duration * o.rate);
    std::vector<double> late_us;
    late_us.reserve(static_cast<std::size_t>(ticks));
    std::size_t idx = 0;
    for (long k = 0; k < ticks; ++k) {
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
    return s.send_failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
