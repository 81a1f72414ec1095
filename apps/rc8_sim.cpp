// 09 — parallax_rc8_sim: a simulated DENSO RC8 controller on UDP or TCP. It answers b-CAP
// as the controller of a VP-6242 would (parallax/sim/rc8_sim.hpp says what it plays and
// docs/io.md, "The simulated RC8", what is DENSO's and what is ours) and logs every request it
// took or refused. It is the controller of parallax_stream's and parallax_robot's tests, and a
// safe first target for a lab's own b-CAP code.
//
//   parallax_rc8_sim [--transport udp|tcp] [--host 127.0.0.1] [--port 5007] [--log FILE]
//   [--duration S]
//                    [--cycle-ms 8] [--missed-cycles 3] [--buffer 4]
//                    [--buf-full-after N --buf-full-count K] [--error-after N [--error-code HEX]]
//                    [--freeze-after N] [--exit-on-service-stop]
//
// It prints a summary at the end: after --duration, after Service_Stop with
// --exit-on-service-stop, or after SIGINT/SIGTERM (exit 130/143).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <parallax/io/rt_loop.hpp>
#include <parallax/sim/rc8_sim.hpp>
#include <string>

#include "cli.hpp"

namespace {

using namespace parallax::io;
using namespace parallax::io::bcap;
using parallax::sim::function_name;
using parallax::sim::Rc8Config;
using parallax::sim::Rc8LogEntry;
using parallax::sim::Rc8Sim;
using parallax::sim::serve_one;
using parallax::sim::serve_one_tcp;
using parallax::sim::TcpServe;

void write_log(std::FILE* f, const Rc8LogEntry& e) {
  if (!f) return;
  if (e.malformed) {
    std::fprintf(f, "%.6f malformed datagram: not answered\n", e.t);
    return;
  }
  char hr[64];
  std::fprintf(f, "%.6f serial=%u reserved=%u %s%s%s -> %s %s\n", e.t, e.serial, e.reserved,
               function_name(e.function), e.command[0] ? " " : "", e.command,
               describe_hresult(e.hresult, hr, sizeof hr),
               e.retry         ? "retry (stored reply)"
               : e.hresult < 0 ? "refused"
                               : "accepted");
}

}  // namespace

int main(int argc, char** argv) {
  std::string host = "127.0.0.1", log_path, error_code = "0xA0000107", transport = "udp";
  int port = kDefaultPort, missed = 3, buffer = 4, buf_full_count = 0;
  long buf_full_after = -1, error_after = -1, freeze_after = -1;
  double duration = 0, cycle_ms = 8;
  bool exit_on_stop = false;
  cli::Parser cli(
      "parallax_rc8_sim",
      "[--transport udp|tcp] [--host H] [--port P] [--log FILE] [--duration S] [--cycle-ms MS]\n"
      "       [--missed-cycles N]"
      "       [--buffer N] [--buf-full-after N --buf-full-count K] [--error-after N [--error-code "
      "HEX]]\n"
      "       [--freeze-after N] [--exit-on-service-stop]",
      "A simulated DENSO RC8 that answers b-CAP over UDP or TCP: the session state machine,\n"
      "slave mode (J type) with its buffer and 8 ms cycle, the VP-6242's joint limits and a\n"
      "joint speed, E_BUF_FULL, and a log of every request it accepted or refused.");
  cli.choice("--transport", &transport, {"udp", "tcp"},
             "b-CAP over UDP datagrams or a TCP stream (one client at a time)");
  cli.text("--host", &host, "H", "address to listen on");
  cli.integer("--port", &port, "[1, 65535]", "UDP or TCP port (DENSO's b-CAP port is 5007)");
  cli.text("--log", &log_path, "FILE", "write one line per request to FILE");
  cli.number("--duration", &duration, "[0, 3600]", "s",
             "stop after this long (0: run until a signal)");
  cli.number("--cycle-ms", &cycle_ms, "[1, 100]", "ms", "the slave-mode cycle");
  cli.integer("--missed-cycles", &missed, "[0, 100000]",
              "empty slave cycles in a row tolerated before the controller errs");
  cli.integer("--buffer", &buffer, "[1, 64]", "slave-mode buffer depth [points]");
  cli.integer("--buf-full-after", &buf_full_after, "[-1, 1000000000]",
              "after N accepted slvMove, answer E_BUF_FULL ...");
  cli.integer("--buf-full-count", &buf_full_count, "[0, 1000000]", "... K times in a row");
  cli.integer("--error-after", &error_after, "[-1, 1000000000]",
              "after N accepted slvMove, answer an error HRESULT and err");
  cli.text("--error-code", &error_code, "HEX",
           "the HRESULT of --error-after (default E_SIM_INJECTED 0xA0000107)");
  cli.integer("--freeze-after", &freeze_after, "[-1, 1000000000]",
              "after N accepted slvMove, stop answering (a frozen controller)");
  cli.flag("--exit-on-service-stop", &exit_on_stop, "exit after answering Service_Stop");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  char* end = nullptr;
  const unsigned long code = std::strtoul(error_code.c_str(), &end, 16);
  if (end == error_code.c_str() || *end != '\0' || code > 0xFFFFFFFFul ||
      (code & 0x80000000ul) == 0) {
    std::fprintf(
        stderr,
        "parallax_rc8_sim: --error-code must be a failing HRESULT in hex (top bit set), got '%s'\n",
        error_code.c_str());
    return 2;
  }
  Rc8Config c;
  c.cycle = cycle_ms / 1000.0;
  c.missed_cycles = missed;
  c.buffer = static_cast<std::size_t>(buffer);
  c.buf_full_after = buf_full_after;
  c.buf_full_count = buf_full_count;
  c.error_after = error_after;
  c.error_code = static_cast<std::int32_t>(static_cast<std::uint32_t>(code));
  std::FILE* log = nullptr;
  if (!log_path.empty() && !(log = std::fopen(log_path.c_str(), "w"))) {
    std::fprintf(stderr, "parallax_rc8_sim: cannot write the log '%s'\n", log_path.c_str());
    return 1;
  }
  cli::install_stop_signals();
  // The controller answers within its cycle: real-time scheduling when permitted, above
  // parallax_robot's (80), as a real RC8 is its own machine and never waits for the PC's load.
  const RealtimeReport rt = try_realtime(85);
  std::printf("parallax_rc8_sim: %s\n", rt.notice.c_str());
  try {
    const bool tcp = transport == "tcp";
    UdpSocket socket;
    TcpListener listener;
    std::optional<TcpStream> conn;
    if (tcp)
      listener = TcpListener::bind(host, static_cast<std::uint16_t>(port));
    else
      socket = UdpSocket::bind(host, static_cast<std::uint16_t>(port));
    Rc8Sim sim(c);
    const auto start = std::chrono::steady_clock::now();
    auto now = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };
    std::printf(
        "parallax_rc8_sim: listening on %s %s (cycle %.1f ms, buffer %d, %d missed cycles "
        "tolerated)\n",
        tcp ? "TCP" : "UDP", Endpoint::describe(host, static_cast<std::uint16_t>(port)).c_str(),
        cycle_ms, buffer, missed);
    std::fflush(stdout);
    long requests = 0, refused = 0, dropped = 0;
    bool frozen = false, stopped = false;
    while (!cli::stop_requested() && !stopped && (duration <= 0 || now() < duration)) {
      if (!frozen && freeze_after >= 0 && sim.accepted_moves() >= freeze_after) {
        frozen = true;
        std::printf("parallax_rc8_sim: frozen after %ld slvMove: no more answers\n",
                    sim.accepted_moves());
        std::fflush(stdout);
        if (log) std::fprintf(log, "%.6f frozen: no more answers\n", now());
      }
      if (tcp && !conn) {
        conn = listener.accept(5);
        if (conn && log) std::fprintf(log, "%.6f TCP connection accepted\n", now());
        continue;
      }
      if (frozen) {
        std::uint8_t buf[1024];
        std::size_t n = 0;
        if (tcp) {
          if (conn->receive_exact(buf, 1, 5) == IoStatus::ok) ++dropped;  // bytes, over TCP
        } else if (socket.receive(buf, sizeof buf, &n, 5) == IoStatus::ok) {
          ++dropped;
        }
        continue;
      }
      Rc8LogEntry e;
      if (tcp) {
        const TcpServe served = serve_one_tcp(*conn, sim, now, 2, &e);
        if (served == TcpServe::idle) continue;
        if (served != TcpServe::served) {
          if (log)
            std::fprintf(log, "%.6f TCP connection %s\n", now(),
                         served == TcpServe::garbled ? "closed: not b-CAP framing" : "closed");
          conn.reset();
          continue;
        }
      } else if (!serve_one(socket, sim, now, 2, &e)) {
        continue;
      }
      ++requests;
      if (!e.malformed && e.hresult < 0) ++refused;
      write_log(log, e);
      if (log &&
          (e.hresult < 0 || e.function != kRobotExecute || !same_command(e.command, "slvMove")))
        std::fflush(log);
      if (exit_on_stop && !e.malformed && e.function == kServiceStop) stopped = true;
    }
    char hr[64];
    std::printf(
        "parallax_rc8_sim: %ld requests, %ld refused, %ld dropped while frozen; %ld slvMove "
        "accepted, %ld refused, %ld E_BUF_FULL, %ld retries; %ld cycles; controller error %s; "
        "joints [deg] %.3f %.3f %.3f %.3f %.3f %.3f\n",
        requests, refused, dropped, sim.accepted_moves(), sim.refused_moves(),
        sim.buf_full_replies(), sim.retries(), sim.cycles(),
        sim.error() ? describe_hresult(sim.error(), hr, sizeof hr) : "none", sim.joints_deg()[0],
        sim.joints_deg()[1], sim.joints_deg()[2], sim.joints_deg()[3], sim.joints_deg()[4],
        sim.joints_deg()[5]);
    if (log) std::fclose(log);
    return cli::exit_code(0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    if (log) std::fclose(log);
    return 1;
  }
}
