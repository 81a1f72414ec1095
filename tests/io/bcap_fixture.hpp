// The simulated RC8 on a loopback UDP port (or TCP, one client at a time) in a thread of the
// test: the controller every b-CAP client test talks to. Every request the simulator saw is
// kept.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <parallax/sim/rc8_sim.hpp>
#include <string>
#include <thread>
#include <vector>

namespace ptest_bcap {

/// The simulator's defaults, but 125 missed cycles (1 s) tolerated: a test thread that a loaded
/// machine (CI, the sanitizers) holds up must not put the controller in error unless the test
/// is about that.
inline parallax::sim::Rc8Config relaxed() {
  parallax::sim::Rc8Config c;
  c.missed_cycles = 125;
  return c;
}

class SimThread {
 public:
  explicit SimThread(const parallax::sim::Rc8Config& config = relaxed(),
                     parallax::io::bcap::Transport transport = parallax::io::bcap::Transport::udp)
      : sim_(config),
        tcp_(transport == parallax::io::bcap::Transport::tcp),
        start_(std::chrono::steady_clock::now()) {
    if (tcp_)
      listener_ = parallax::io::TcpListener::bind("127.0.0.1", 0);
    else
      socket_ = parallax::io::UdpSocket::bind("127.0.0.1", 0);
    log_.reserve(4096);
    thread_ = std::thread([this] { run(); });
  }
  ~SimThread() { stop(); }

  std::uint16_t port() const { return tcp_ ? listener_.local_port() : socket_.local_port(); }
  /// TCP connections closed by the client, or broken, so far.
  int closed_connections() const { return closed_; }
  /// Stops answering (a frozen controller); requests are still read and dropped.
  void freeze() {
    frozen_ = true;
    while (!frozen_seen_) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  /// Ends the thread (a killed controller): nothing reads the port any more.
  void stop() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }
  std::vector<parallax::sim::Rc8LogEntry> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  /// The Robot_Execute commands and other function names in the order the simulator took them.
  std::vector<std::string> calls() {
    std::vector<std::string> out;
    for (const auto& e : log()) {
      if (e.malformed) continue;
      out.push_back(e.function == parallax::io::bcap::kRobotExecute
                        ? std::string(e.command)
                        : std::string(parallax::sim::function_name(e.function)));
    }
    return out;
  }
  template <class F>
  auto with_sim(F&& f) {
    std::lock_guard<std::mutex> lock(mutex_);
    return f(sim_);
  }

 private:
  void run() {
    auto now = [this] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    };
    while (running_) {
      if (tcp_ && !conn_) {
        conn_ = listener_.accept(5);
        continue;
      }
      if (frozen_) {
        frozen_seen_ = true;
        std::uint8_t buf[1024];
        std::size_t n = 0;
        if (tcp_)
          (void)conn_->receive_exact(buf, 1, 5);
        else
          (void)socket_.receive(buf, sizeof buf, &n, 5);
        continue;
      }
      std::lock_guard<std::mutex> lock(mutex_);
      parallax::sim::Rc8LogEntry e;
      if (!tcp_) {
        if (parallax::sim::serve_one(socket_, sim_, now, 2, &e)) log_.push_back(e);
        continue;
      }
      const parallax::sim::TcpServe served = parallax::sim::serve_one_tcp(*conn_, sim_, now, 2, &e);
      if (served == parallax::sim::TcpServe::served) log_.push_back(e);
      if (served == parallax::sim::TcpServe::closed || served == parallax::sim::TcpServe::garbled) {
        conn_.reset();
        ++closed_;
      }
    }
  }

  parallax::sim::Rc8Sim sim_;
  bool tcp_ = false;
  parallax::io::UdpSocket socket_;
  parallax::io::TcpListener listener_;
  std::optional<parallax::io::TcpStream> conn_;
  std::atomic<int> closed_{0};
  std::chrono::steady_clock::time_point start_;
  std::atomic<bool> running_{true}, frozen_{false}, frozen_seen_{false};
  std::mutex mutex_;
  std::vector<parallax::sim::Rc8LogEntry> log_;
  std::thread thread_;
};

}  // namespace ptest_bcap
