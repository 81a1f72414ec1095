// 05 — parallax_receive: listens for joint commands, validates every datagram with the chosen
// codec, and prints each rejection with its reason, then the rate, the arrival jitter and the
// last joints — a stand-in for the robot controller when trying parallax_stream on loopback.
//
//   parallax_receive [--host H] [--port P] [--codec raw|framed|bcap] [--duration S]
//                    [--big-endian]   (raw only)
#include <parallax/io/joint_command_writer.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace {

using namespace parallax::io;

struct Options {
  std::string host = "127.0.0.1";
  int port = 5000;
  Codec codec = Codec::framed;
  double duration = 10;
  ByteOrder order = ByteOrder::little;
};

bool parse(int argc, char** argv, Options& o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--big-endian") {
      o.order = ByteOrder::big;
      continue;
    }
    if (i + 1 >= argc) return std::fprintf(stderr, "parallax_receive: %s needs a value\n", a.c_str()), false;
    const char* v = argv[++i];
    char* end = nullptr;
    const double d = std::strtod(v, &end);
    const bool num = end != v && *end == '\0';
    if (a == "--host") {
      o.host = v;
    } else if (a == "--port") {
      if (!num || !(d >= 1 && d <= 65535)) return std::fprintf(stderr, "parallax_receive: --port %s: must be 1…65535\n", v), false;
      o.port = static_cast<int>(d);
    } else if (a == "--codec") {
      if (!parse_codec(v, &o.codec))
        return std::fprintf(stderr, "parallax_receive: --codec %s: must be raw, framed or bcap\n", v), false;
    } else if (a == "--duration") {
      if (!num || !(d > 0 && d <= 3600)) return std::fprintf(stderr, "parallax_receive: --duration %s: must be in (0, 3600] s\n", v), false;
      o.duration = d;
    } else {
      return std::fprintf(stderr, "parallax_receive: unknown option %s\n", a.c_str()), false;
    }
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!parse(argc, argv, o)) {
    std::fprintf(stderr, "usage: parallax_receive [--host H] [--port P] [--codec raw|framed|bcap] "
                         "[--duration S] [--big-endian]\n");
    return 2;
  }
  try {
    UdpSocket rx = UdpSocket::bind(o.host, static_cast<std::uint16_t>(o.port));
    std::printf("parallax_receive: %s on %s:%d for %.1f s\n", to_string(o.codec), o.host.c_str(),
                o.port, o.duration);
    std::fflush(stdout);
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
      if (now >= stop) break;
      const int wait_ms = static_cast<int>(std::chrono::duration<double, std::milli>(stop - now).count()) + 1;
      std::size_t n = 0;
      Endpoint from;
      const IoStatus st = rx.receive(buf, sizeof buf, &n, std::min(wait_ms, 200), &from);
      if (st == IoStatus::timeout) continue;
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (st != IoStatus::ok) {
        ++rejected;
        std::printf("  rejected at %.3f s from %s: %s\n", t, from.to_string().c_str(), to_string(st));
        continue;
      }
      WireStatus w = WireStatus::ok;
      if (o.codec == Codec::raw) {
        w = raw::decode(buf, n, joints, 6, o.order);
        count = 6;
      } else if (o.codec == Codec::framed) {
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
        std::printf("  rejected at %.3f s from %s (%zu bytes): %s\n", t, from.to_string().c_str(), n,
                    to_string(w));
        continue;
      }
      arrivals.push_back(t);
    }
    std::printf("parallax_receive: received %zu valid packets, rejected %ld\n", arrivals.size(), rejected);
    if (arrivals.size() >= 2) {
      std::vector<double> gaps;
      for (std::size_t k = 1; k < arrivals.size(); ++k) gaps.push_back(1e3 * (arrivals[k] - arrivals[k - 1]));
      double mean = 0;
      for (double g : gaps) mean += g;
      mean /= static_cast<double>(gaps.size());
      double var = 0;
      for (double g : gaps) var += (g - mean) * (g - mean);
      const double sd = std::sqrt(var / static_cast<double>(gaps.size()));
      const auto mm = std::minmax_element(gaps.begin(), gaps.end());
      std::printf("parallax_receive: rate %.1f Hz; interval mean %.3f ms, sd %.3f ms, min %.3f ms, "
                  "max %.3f ms\n",
                  1e3 / mean, mean, sd, *mm.first, *mm.second);
      std::printf("parallax_receive: last joints [%s]", o.codec == Codec::bcap ? "deg" : "rad");
      for (std::size_t i = 0; i < count; ++i) std::printf(" %.4f", joints[i]);
      std::printf("\n");
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
