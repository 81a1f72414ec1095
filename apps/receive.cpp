// 05 — parallax_receive: listens for joint commands, validates every datagram with the chosen
// codec, and prints each rejection with its reason, then the rate, the arrival jitter and the
// last joints — a stand-in for the robot controller when trying parallax_stream on loopback.
//
//   parallax_receive [--host H] [--port P] [--codec raw|framed|bcap] [--duration S]
//                    [--big-endian]   (raw only)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <parallax/io/joint_command_writer.hpp>
#include <string>
#include <vector>

#include "cli.hpp"
#include "codec_names.hpp"

namespace {

using namespace parallax::io;

struct Options {
  std::string host = "127.0.0.1";
  int port = 5000;
  std::string codec = "framed";
  double duration = 10;
  bool big_endian = false;
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  cli::Parser cli(
      "parallax_receive",
      "[--host H] [--port P] [--codec raw|framed|bcap] [--duration S] [--big-endian]",
      "Listens for joint commands, validates every datagram with the codec, prints each\n"
      "rejection with its reason, then the rate, the arrival jitter and the last joints.\n"
      "Exits 1 if no valid packet arrived; 130/143 after SIGINT/SIGTERM (summary first).");
  cli.text("--host", &o.host, "H", "address to listen on");
  cli.integer("--port", &o.port, "[1, 65535]", "UDP port");
  cli.choice("--codec", &o.codec, {"raw", "framed", "bcap"}, "wire format to validate");
  cli.number("--duration", &o.duration, "(0, 3600]", "s", "how long to listen");
  cli.flag("--big-endian", &o.big_endian, "raw codec: big-endian doubles");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  Codec codec = Codec::framed;
  (void)cli::parse_codec_name(o.codec, &codec);
  const ByteOrder order = o.big_endian ? ByteOrder::big : ByteOrder::little;
  cli::install_stop_signals();
  try {
    UdpSocket rx = UdpSocket::bind(o.host, static_cast<std::uint16_t>(o.port));
    std::printf("parallax_receive: %s on %s:%d for %.1f s\n", cli::codec_name(codec),
                o.host.c_str(), o.port, o.duration);
    const auto start = std::chrono::steady_clock::now();
    const auto stop = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(o.duration));
    std::vector<double> arrivals;
    double joints[9] = {};
    std::size_t count = 0;
    long rejected = 0;
    std::uint8_t buf[2048];
    std::uint32_t last_seq = 0;
    for (;;) {
      const auto now = std::chrono::steady_clock::now();
      if (now >= stop || cli::stop_requested()) break;
      const int wait_ms =
          static_cast<int>(std::chrono::duration<double, std::milli>(stop - now).count()) + 1;
      std::size_t n = 0;
      Endpoint from;
      const IoStatus st = rx.receive(buf, sizeof buf, &n, std::min(wait_ms, 200), &from);
      if (st == IoStatus::timeout) continue;
      const double t =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (st != IoStatus::ok) {
        ++rejected;
        std::printf("  rejected at %.3f s from %s: %s\n", t, from.to_string().c_str(),
                    to_string(st));
        continue;
      }
      WireStatus w = WireStatus::ok;
      if (codec == Codec::raw) {
        w = raw::decode(buf, n, joints, 6, order);
        count = 6;
      } else if (codec == Codec::framed) {
        framed::JointCommand m;
        w = framed::decode(buf, n, m);
        if (w == WireStatus::ok) {
          if (last_seq != 0 && m.sequence != last_seq + 1)
            std::printf("  sequence %u after %u (%s)\n", m.sequence, last_seq,
                        m.sequence > last_seq ? "gap" : "older or repeated");
          last_seq = m.sequence;
          count = m.count;
          for (std::size_t i = 0; i < count; ++i) joints[i] = m.q[i];
        }
      } else {
        bcap::SlvMove m;
        w = bcap::decode_slv_move(buf, n, m);
        if (w == WireStatus::ok) {
          count = m.count;
          for (std::size_t i = 0; i < count; ++i) joints[i] = m.joints_deg[i];
        }
      }
      if (w != WireStatus::ok) {
        ++rejected;
        std::printf("  rejected at %.3f s from %s (%zu bytes): %s\n", t, from.to_string().c_str(),
                    n, to_string(w));
        continue;
      }
      arrivals.push_back(t);
    }
    std::printf("parallax_receive: received %zu valid packets, rejected %ld\n", arrivals.size(),
                rejected);
    if (arrivals.size() >= 2) {
      std::vector<double> gaps;
      for (std::size_t k = 1; k < arrivals.size(); ++k)
        gaps.push_back(1e3 * (arrivals[k] - arrivals[k - 1]));
      double mean = 0;
      for (double g : gaps) mean += g;
      mean /= static_cast<double>(gaps.size());
      double var = 0;
      for (double g : gaps) var += (g - mean) * (g - mean);
      const double sd = std::sqrt(var / static_cast<double>(gaps.size()));
      const auto mm = std::minmax_element(gaps.begin(), gaps.end());
      std::printf(
          "parallax_receive: rate %.1f Hz; interval mean %.3f ms, sd %.3f ms, min %.3f ms, "
          "max %.3f ms\n",
          1e3 / mean, mean, sd, *mm.first, *mm.second);
      std::printf("parallax_receive: last joints [%s]", codec == Codec::bcap ? "deg" : "rad");
      for (std::size_t i = 0; i < count; ++i) std::printf(" %.4f", joints[i]);
      std::printf("\n");
    }
    if (cli::stop_requested()) std::printf("parallax_receive: stopped by signal\n");
    return cli::exit_code(arrivals.empty() ? 1 : 0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
