// 12 — parallax_relay: a hostile link between two UDP endpoints for fault tests. It
// forwards every datagram from --listen-port to --to-port, losing, duplicating and reordering
// them with the given probabilities (each independent, from --seed): a reordered datagram is
// held back and sent after the next one. It prints what it did at the end.
//
//   parallax_relay --listen-port P --to-port P [--host H] [--loss F] [--duplicate F]
//                  [--reorder F] [--seed N] [--duration S]
#include <chrono>
#include <cstdio>
#include <parallax/io/udp_socket.hpp>
#include <random>
#include <vector>

#include "cli.hpp"

int main(int argc, char** argv) {
  using namespace parallax::io;
  std::string host = "127.0.0.1";
  int listen_port = 0, to_port = 0, seed = 1;
  double loss = 0, duplicate = 0, reorder = 0, duration = 0;
  cli::Parser cli(
      "parallax_relay",
      "--listen-port P --to-port P [--host H] [--loss F] [--duplicate F] [--reorder F] [--seed N]\n"
      "       [--duration S]",
      "Forwards UDP datagrams from one port to another, losing, duplicating and reordering\n"
      "them at random: the hostile link of the fault tests.");
  cli.integer("--listen-port", &listen_port, "[1, 65535]", "where the sender sends");
  cli.integer("--to-port", &to_port, "[1, 65535]", "where the receiver listens");
  cli.text("--host", &host, "H", "address of both");
  cli.number("--loss", &loss, "[0, 1]", "", "probability that a datagram is dropped");
  cli.number("--duplicate", &duplicate, "[0, 1]", "", "probability that a datagram is sent twice");
  cli.number("--reorder", &reorder, "[0, 1]", "",
             "probability that a datagram is held back behind the next");
  cli.integer("--seed", &seed, "[1, 1000000]", "random seed");
  cli.number("--duration", &duration, "[0, 3600]", "s", "stop after this long (0: until a signal)");
  if (const int rc = cli.parse(argc, argv); rc >= 0) return rc;
  if (listen_port == 0 || to_port == 0) {
    std::fprintf(stderr, "parallax_relay: --listen-port and --to-port are required\n");
    return 2;
  }
  cli::install_stop_signals();
  try {
    UdpSocket in = UdpSocket::bind(host, static_cast<std::uint16_t>(listen_port));
    UdpSocket out = UdpSocket::connect(host, static_cast<std::uint16_t>(to_port));
    std::mt19937_64 gen(static_cast<std::uint64_t>(seed));
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::uint8_t> buf(65536), held;
    long received = 0, lost = 0, duplicated = 0, reordered = 0, sent = 0;
    const auto start = std::chrono::steady_clock::now();
    while (!cli::stop_requested() &&
           (duration <= 0 ||
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() <
                duration)) {
      std::size_t n = 0;
      if (in.receive(buf.data(), buf.size(), &n, 20) != IoStatus::ok) continue;
      ++received;
      if (u(gen) < loss) {
        ++lost;
        continue;
      }
      const bool twice = u(gen) < duplicate;
      if (held.empty() && u(gen) < reorder) {
        held.assign(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
        ++reordered;
        continue;
      }
      sent += out.send(buf.data(), n) == IoStatus::ok;
      if (twice) {
        sent += out.send(buf.data(), n) == IoStatus::ok;
        ++duplicated;
      }
      if (!held.empty()) {  // the held-back one, now behind a newer one
        sent += out.send(held.data(), held.size()) == IoStatus::ok;
        held.clear();
      }
    }
    std::printf("parallax_relay: %ld received, %ld lost, %ld duplicated, %ld reordered, %ld sent\n",
                received, lost, duplicated, reordered, sent);
    return cli::exit_code(0);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "parallax_relay: %s\n", e.what());
    return 1;
  }
}
