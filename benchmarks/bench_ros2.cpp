// Publish → receive latency on loopback between two processes, the DDS path beside the UDP
// path (docs/performance.md, "ROS 2 topics over DDS"):
//
// - BM_Twist_Dds: geometry_msgs/TwistStamped at 1 kHz, default QoS (reliable, keep last 10);
// - BM_Twist_Udp: the same six doubles as a framed joint-command packet over UDP (the lab's
//   link), at 1 kHz;
// - BM_StereoImages_Dds_SensorData / _Default: two 640×480 rgb8 sensor_msgs/Image (left,
//   right) at 30 Hz, with sensor-data QoS (best effort, keep last 5) and with the default
//   (reliable, keep last 10). The UDP link has no image path (a datagram holds at most
//   64 KiB), so these have no UDP side. A best-effort pair whose echo does not come back
//   within 200 ms is counted in `lost`, not in the percentiles.
//
// A child process echoes every sample back on a second topic (or port); the latency of one
// sample is half its round trip, taken with the steady clock around the write and the wait
// for the echo. Each benchmark reports p50 and p99 of those halves as counters (in µs), and
// its manual time is their mean. Both processes block in waits (a DDS waitset; poll(2) for
// UDP), never spin. The DDS runs take CYCLONEDDS_URI and ROS_DOMAIN_ID from the environment
// (the smoke test: loopback only, its own domain).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <parallax/io/framed.hpp>
#include <parallax/io/udp_socket.hpp>
#include <parallax/ros2/dds.hpp>
#include <thread>
#include <vector>

namespace {

using namespace parallax;
using Clock = std::chrono::steady_clock;

/// Runs `child` in a forked process (before any DDS entity exists in it) and kills it when
/// destroyed.
class Child {
 public:
  template <class F>
  explicit Child(F child) {
    pid_ = fork();
    if (pid_ == 0) {
      try {
        child();
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_ros2: the echo process: %s\n", e.what());
        _exit(1);
      }
      _exit(0);
    }
  }
  ~Child() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  bool ok() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
};

void report(benchmark::State& state, std::vector<double>& half_rtt_us) {
  if (half_rtt_us.empty()) return;
  std::sort(half_rtt_us.begin(), half_rtt_us.end());
  const auto at = [&](double q) {
    return half_rtt_us[std::min(half_rtt_us.size() - 1,
                                static_cast<std::size_t>(q * half_rtt_us.size()))];
  };
  state.counters["p50_us"] = at(0.50);
  state.counters["p99_us"] = at(0.99);
  state.counters["samples"] = static_cast<double>(half_rtt_us.size());
}

/// Waits for samples on `reader` (a waitset on its data), up to `timeout`; how many it took.
template <class M>
int wait_take(ros2::Reader<M>& reader, dds_entity_t waitset, dds_duration_t timeout) {
  if (const int n = reader.take_latest(); n > 0) return n;
  if (dds_waitset_wait(waitset, nullptr, 0, timeout) <= 0) return 0;
  return reader.take_latest();
}

template <class M>
dds_entity_t waitset_on(ros2::Participant& p, ros2::Reader<M>& r) {
  const dds_entity_t ws = dds_create_waitset(p.handle());
  const dds_entity_t cond = dds_create_readcondition(r.handle(), DDS_ANY_STATE);
  dds_waitset_attach(ws, cond, 0);
  return ws;
}

/// Sends `per_period` samples `make(i)` every `period`, waits for their echoes, keeps half
/// the round trip of the last.
template <class M, class Make>
void ping_pong_dds(benchmark::State& state, const char* ping, const char* pong,
                   const ros2::Qos& qos, std::chrono::nanoseconds period, int per_period,
                   Make make) {
  Child echo([&] {
    ros2::Participant p;
    ros2::Reader<M> in(p, ping, qos);
    ros2::Writer<M> out(p, pong, qos);
    const dds_entity_t ws = waitset_on(p, in);
    for (;;) {
      (void)dds_waitset_wait(ws, nullptr, 0, DDS_SECS(30));
      while (in.take_next()) out.write(in.latest());
    }
  });
  ros2::Participant p;
  ros2::Writer<M> out(p, ping, qos);
  ros2::Reader<M> in(p, pong, qos);
  const dds_entity_t ws = waitset_on(p, in);
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while ((out.status().matched == 0 || in.status().matched == 0) && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (!echo.ok() || out.status().matched == 0 || in.status().matched == 0) {
    state.SkipWithError("the echo process never matched");
    return;
  }
  std::vector<double> half;
  half.reserve(100000);
  auto next = Clock::now();
  int i = 0;
  long lost = 0;
  for (auto _ : state) {
    std::this_thread::sleep_until(next);
    next += period;
    const auto t0 = Clock::now();
    for (int k = 0; k < per_period; ++k) out.write(make(i++));
    int echoed = 0;
    bool got = true;
    while (got && echoed < per_period) {
      const int n = wait_take(in, ws, DDS_MSECS(200));
      echoed += n;
      got = n > 0;
    }
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (!got) {  // a sample (or its echo) lost: best effort may, reliable must not
      ++lost;
      (void)in.take_latest();  // a late echo is not the next one's
      next = Clock::now() + period;
      state.SetIterationTime(1e-6 * us);
      continue;
    }
    state.SetIterationTime(0.5e-6 * us);
    half.push_back(0.5 * us);
  }
  report(state, half);
  state.counters["lost"] = static_cast<double>(lost);
  state.counters["write_failed"] = static_cast<double>(out.failed());
  if (half.empty()) state.SkipWithError("no echo came back");
}

void BM_Twist_Dds(benchmark::State& state) {
  char frame[] = "parallax_sensor";
  ros2::msg::TwistStamped m{};
  m.header.frame_id = frame;
  ping_pong_dds<ros2::msg::TwistStamped>(
      state, "/bench/twist_ping", "/bench/twist_pong", ros2::Qos::default_profile(),
      std::chrono::milliseconds(1), 1, [&](int i) -> const auto& {
        m.header.stamp = ros2::to_time(i);
        m.twist.linear.x = 1e-3 * i;
        return m;
      });
}

/// Two 640×480 rgb8 images (left, right) every 33.3 ms; the pair's latency until both echoes
/// are back.
void stereo_images(benchmark::State& state, const ros2::Qos& qos) {
  static std::vector<std::uint8_t> pixels(640 * 480 * 3, 128);
  char frame[] = "left_camera";
  char enc[] = "rgb8";
  ros2::msg::Image m{};
  m.header.frame_id = frame;
  m.height = 480;
  m.width = 640;
  m.encoding = enc;
  m.step = 640 * 3;
  m.data = {static_cast<std::uint32_t>(pixels.size()), static_cast<std::uint32_t>(pixels.size()),
            pixels.data(), false};
  ping_pong_dds<ros2::msg::Image>(
      state, "/bench/image_ping", "/bench/image_pong", qos, std::chrono::microseconds(33333),
      2, [&](int i) -> const auto& {
        m.header.stamp = ros2::to_time(i);
        pixels[0] = static_cast<std::uint8_t>(i);
        return m;
      });
}
void BM_StereoImages_Dds_SensorData(benchmark::State& state) {
  stereo_images(state, ros2::Qos::sensor_data());
}
void BM_StereoImages_Dds_Default(benchmark::State& state) {
  stereo_images(state, ros2::Qos::default_profile());
}

void BM_Twist_Udp(benchmark::State& state) {
  // loopback ports of the tests' range (27600-27699, apps/CMakeLists.txt), not used by another
  const std::uint16_t ping_port = 27632, pong_port = 27633;
  Child echo([&] {
    io::UdpSocket in = io::UdpSocket::bind("127.0.0.1", ping_port);
    io::UdpSocket out = io::UdpSocket::connect("127.0.0.1", pong_port);
    std::uint8_t buf[io::framed::kMaxPacketSize];
    for (;;) {
      std::size_t n = 0;
      if (in.receive(buf, sizeof buf, &n, 30000) == io::IoStatus::ok) (void)out.send(buf, n);
    }
  });
  io::UdpSocket in = io::UdpSocket::bind("127.0.0.1", pong_port);
  io::UdpSocket out = io::UdpSocket::connect("127.0.0.1", ping_port);
  io::framed::JointCommand c;
  c.count = 6;
  {  // until the child's sockets answer: a probe every 50 ms, for up to 10 s
    std::uint8_t pkt[io::framed::kMaxPacketSize], back[io::framed::kMaxPacketSize];
    std::size_t n = 0, got = 0;
    (void)io::framed::encode(c, pkt, sizeof pkt, &n);
    bool answered = false;
    for (int k = 0; k < 200 && !answered; ++k) {
      (void)out.send(pkt, n);
      answered = in.receive(back, sizeof back, &got, 50) == io::IoStatus::ok;
    }
    if (!echo.ok() || !answered) {
      state.SkipWithError("the echo process never answered");
      return;
    }
    while (in.receive(back, sizeof back, &got, 20) == io::IoStatus::ok) {
    }  // late answers to the probes
  }
  std::vector<double> half;
  half.reserve(100000);
  auto next = Clock::now();
  std::uint32_t i = 0;
  for (auto _ : state) {
    std::this_thread::sleep_until(next);
    next += std::chrono::milliseconds(1);
    c.sequence = ++i;
    c.q[0] = 1e-3 * i;
    std::uint8_t pkt[io::framed::kMaxPacketSize], back[io::framed::kMaxPacketSize];
    std::size_t n = 0, got = 0;
    const auto t0 = Clock::now();
    (void)io::framed::encode(c, pkt, sizeof pkt, &n);
    (void)out.send(pkt, n);
    const io::IoStatus st = in.receive(back, sizeof back, &got, 500);
    const double us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
    if (st != io::IoStatus::ok) {
      state.SkipWithError("an echo did not come back within 500 ms");
      break;
    }
    state.SetIterationTime(0.5e-6 * us);
    half.push_back(0.5 * us);
  }
  report(state, half);
}

}  // namespace

// Paced runs: a fixed number of samples (3 s of twists at 1 kHz, 5 s of pairs at 30 Hz), not
// Google Benchmark's time-driven count, which a 1 kHz pace would stretch to minutes.
// --quick (the smoke test): 100 twists and 10 pairs, to see that it works.
int main(int argc, char** argv) {
  bool quick = false;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else
      argv[kept++] = argv[i];
  }
  argc = kept;
  const benchmark::IterationCount twists = quick ? 100 : 3000, pairs = quick ? 10 : 150;
  benchmark::RegisterBenchmark("BM_Twist_Dds", BM_Twist_Dds)
      ->UseManualTime()
      ->Iterations(twists)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Twist_Udp", BM_Twist_Udp)
      ->UseManualTime()
      ->Iterations(twists)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_StereoImages_Dds_SensorData", BM_StereoImages_Dds_SensorData)
      ->UseManualTime()
      ->Iterations(pairs)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_StereoImages_Dds_Default", BM_StereoImages_Dds_Default)
      ->UseManualTime()
      ->Iterations(pairs)
      ->Unit(benchmark::kMicrosecond);
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
