// 04 — parallax_stream: the simulated servo loop's DENSO joint commands, streamed over UDP at a
// fixed rate, as a robot PC would stream them to the controller (thesis §5.1).
//
// The thesis §4.2.2 grasp (parallel rig, KF bank, PI law) is simulated first at 1 kHz; its joint
// velocities are then played in real time into a JointCommandWriter, which integrates them from
// the arm's start position within the DENSO limits and sends a packet every period:
//   raw     6 float64 joint positions [rad], little-endian (Simulink UDP Receive / QUARC)
//   framed  Parallax's framed joint command [rad] with sequence number and timestamp
//   bcap    DENSO b-CAP (RC8 slave mode; see docs/io.md): by default the whole session —
//           Service_Start … TakeArm, Motor, CurJnt (the start), slvChangeMode, slvMove with every
//           reply read, and the orderly shutdown, also on SIGINT/SIGTERM and on a controller
//           error (port 5007 unless --port); --no-session sends the bare slvMove stream of
//           earlier versions, for a tool that holds the session itself
// The loop runs on absolute deadlines (clock_nanosleep, TIMER_ABSTIME), with SCHED_FIFO and
// mlockall when permitted; at the end it prints the rate and the wake-up lateness p50/p99/max.
//
//   parallax_stream [--host H] [--port P] [--codec raw|framed|bcap] [--rate HZ] [--duration S]
//                   [--bcap-handle N] [--no-session] [--timeout-ms MS] [--attempts N]
//                   [--bcap-transport udp|tcp]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <parallax/io/bcap_session.hpp>
#include <parallax/io/joint_command_writer.hpp>
#include <parallax/io/rt_loop.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bcap_report.hpp"
#include "cli.hpp"
#include "codec_names.hpp"
#include "thesis/experiments.hpp"

namespace {

using namespace parallax;

struct Options {
  std::string host = "127.0.0.1";
  int port = 5000;
  std::string codec = "framed";
  double rate = 125;
  double duration = 5;
  std::int32_t handle = 0;
  bool no_session = false;
  int timeout_ms = 200, attempts = 3;
  std::string bcap_transport = "udp";
};

/// The b-CAP client over the transport asked for (TCP connects here, within the timeout).
parallax::io::bcap::Client bcap_client(const Options& o) {
  const auto port = static_cast<std::uint16_t>(o.port);
  if (o.bcap_transport == "tcp")
    return parallax::io::bcap::Client(
        parallax::io::TcpStream::connect(o.host, port, o.timeout_ms < 1000 ? 1000 : o.timeout_ms),
        {o.timeout_ms, o.attempts});
  return parallax::io::bcap::Client(parallax::io::UdpSocket::connect(o.host, port),
                                    {o.timeout_ms, o.attempts});
}

void print_jitter(const parallax::io::PeriodicLoop& loop, double elapsed) {
  const parallax::io::JitterStats j = loop.stats();
  std::printf(
      "parallax_stream: %ld cycles in %.3f s (%.1f Hz); wake-up lateness p50 %.0f us, p99 %.0f "
      "us, max %.0f us; %ld overruns\n",
      j.cycles, elapsed, static_cast<double>(j.cycles) / elapsed, j.p50_us, j.p99_us, j.max_us,
      j.overruns);
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_stream",
      "[--host H] [--port P] [--codec raw|framed|bcap] [--rate HZ] [--duration S] [--bcap-handle "
      "N]",
      "Simulates the thesis's 4.2.2 grasp (parallel rig, KF bank, PI law) at 1 kHz, then plays\n"
      "its joint velocities in real time into a JointCommandWriter that sends a packet every\n"
      "period; prints the rate and the wake-up lateness. 130/143 after SIGINT/SIGTERM.");
  cli.text("--host", &o.host, "H", "controller address");
  cli.integer("--port", &o.port, "[1, 65535]", "controller UDP port");
  cli.choice("--codec", &o.codec, {"raw", "framed", "bcap"}, "wire format");
  cli.number("--rate", &o.rate, "[1, 2000]", "Hz", "packets per second");
  cli.number("--duration", &o.duration, "[0.1, 15]", "s",
             "how long to stream (the simulated grasp)");
  cli.integer("--bcap-handle", &o.handle, "[-2147483648, 2147483647]",
              "b-CAP robot handle for --no-session (the session gets its own)");
  cli.flag("--no-session", &o.no_session,
           "bcap: the bare slvMove stream, no session and no replies read");
  cli.integer("--timeout-ms", &o.timeout_ms, "[1, 60000]",
              "bcap session: per attempt of a request");
  cli.integer("--attempts", &o.attempts, "[1, 7]",
              "bcap session: attempts per request (DENSO: 1 to 7; UDP only)");
  cli.choice("--bcap-transport", &o.bcap_transport, {"udp", "tcp"},
             "bcap session: over UDP datagrams or a TCP stream (both port 5007)");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  io::Codec codec = io::Codec::framed;
  (void)cli::parse_codec_name(o.codec, &codec);
  const bool session = codec == io::Codec::bcap && !o.no_session;
  if (session && !cli.given("--port")) o.port = io::bcap::kDefaultPort;
  cli::install_stop_signals();
  // The simulated servo loop: every control cycle kept.
  thesis::ThesisSetup setup;
  setup.moving_duration = std::max(1.0, o.duration);
  thesis::CameraModel cam;
  cam.noise_px = 1;
  cam.quantize = true;
  const thesis::ArmModel arm;
  const thesis::ThesisRun run =
      thesis::run_thesis_moving(thesis::Camera::parallel, thesis::Kf::id,
                                thesis::MovingLaw::integral, setup, {}, cam, arm, true, 1);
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
  // The velocity of the simulated grasp at stream time ts.
  std::size_t idx = 0;
  auto qdot_at = [&](double ts) -> const io::JointCommandWriter::Joints& {
    while (idx + 1 < t.size() && t[idx + 1] <= ts) ++idx;
    return qdot[idx];
  };
  const io::RealtimeReport rt = io::try_realtime();
  std::printf("parallax_stream: %s\n", rt.notice.c_str());
  try {
    io::PeriodicLoop loop(static_cast<std::int64_t>(std::llround(1e9 * cfg.period)));
    const long ticks = static_cast<long>(o.duration * o.rate);
    if (session) {
      // The whole b-CAP session: the writer integrates and limits, the session sends each
      // point and reads its reply.
      io::bcap::Client client = bcap_client(o);
      io::bcap::Session bcap(client);
      if (!bcap_report::open("parallax_stream", bcap, o.host, o.port)) return 1;
      io::JointCommandWriter::Joints q0;
      for (int i = 0; i < 6; ++i) q0(i) = bcap.start_joints_deg()[i] * (M_PI / 180.0);
      if (!cfg.limits.within(q0)) {
        std::fprintf(stderr,
                     "parallax_stream: the controller's joints are outside the DENSO limits; not "
                     "streaming\n");
        return 1;
      }
      io::JointCommandWriter writer(cfg, q0, io::UdpSocket());
      std::printf(
          "parallax_stream: b-CAP session to %s:%d open (robot handle %d), streaming at %.0f Hz "
          "for "
          "%.1f s (simulated grasp: parallel rig, KF, PI; grasp error %.2f mm)\n",
          o.host.c_str(), o.port, bcap.robot_handle(), o.rate, o.duration,
          run.metrics.grasp_error_mm);
      std::fflush(stdout);
      double measured[io::bcap::kMaxJoints] = {};
      long accepted = 0;
      loop.start();
      const auto start = std::chrono::steady_clock::now();
      for (long k = 0; k < ticks && !cli::stop_requested() && bcap.streaming(); ++k) {
        const std::int64_t now_ns = loop.wait();
        writer.command_velocity(qdot_at(static_cast<double>(k) * cfg.period), now_ns);
        (void)writer.advance(now_ns);
        double deg[io::bcap::kMaxJoints] = {};
        for (int i = 0; i < 6; ++i) deg[i] = writer.position()(i) * (180.0 / M_PI);
        const io::bcap::MoveResult m = bcap.move(deg);
        if (m.kind == io::bcap::MoveResult::Kind::accepted) {
          ++accepted;
          for (std::size_t i = 0; i < m.count; ++i) measured[i] = m.joints_deg[i];
        }
      }
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      print_jitter(loop, elapsed);
      std::printf(
          "parallax_stream: the controller's last joints [deg] %.3f %.3f %.3f %.3f %.3f %.3f\n",
          measured[0], measured[1], measured[2], measured[3], measured[4], measured[5]);
      return bcap_report::close("parallax_stream", bcap, accepted);
    }
    io::JointCommandWriter writer(
        cfg, arm.q0, io::UdpSocket::connect(o.host, static_cast<std::uint16_t>(o.port)));
    std::printf(
        "parallax_stream: %s%s to %s:%d at %.0f Hz for %.1f s (simulated grasp: parallel rig, "
        "KF, PI; grasp error %.2f mm)\n",
        cli::codec_name(codec), codec == io::Codec::bcap ? " (bare slvMove, no session)" : "",
        o.host.c_str(), o.port, o.rate, o.duration, run.metrics.grasp_error_mm);
    loop.start();
    const auto start = std::chrono::steady_clock::now();
    for (long k = 0; k < ticks && !cli::stop_requested(); ++k) {
      const std::int64_t now_ns = loop.wait();
      writer.command_velocity(qdot_at(static_cast<double>(k) * cfg.period), now_ns);
      const io::TickResult r = writer.tick(now_ns);
      if (r.io != io::IoStatus::ok && writer.stats().send_failures <= 5)
        std::fprintf(stderr, "parallax_stream: send %ld: %s (errno %d: %s)\n", k,
                     io::to_string(r.io), writer.socket().last_errno(),
                     std::strerror(writer.socket().last_errno()));
    }
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const auto& s = writer.stats();
    const auto q = writer.position();
    std::printf("parallax_stream: sent %ld of %ld packets; %ld limited ticks, %ld watchdog ticks\n",
                s.sent, s.ticks, s.limited_ticks, s.watchdog_ticks);
    print_jitter(loop, elapsed);
    std::printf("parallax_stream: last joints [rad] %.4f %.4f %.4f %.4f %.4f %.4f\n", q(0), q(1),
                q(2), q(3), q(4), q(5));
    if (cli::stop_requested()) std::printf("parallax_stream: stopped by signal\n");
    return cli::exit_code(s.send_failures == 0 ? 0 : 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
