// The joint-command writer: every packet delivered in order at the configured rate
// on loopback, the watchdog within one period of its timeout, limits, and no non-finite value
// ever sent.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <random>
#include <thread>

#include "parallax/io/joint_command_writer.hpp"
#include "parallax/robot/denso_vp6242.hpp"

namespace {

using namespace parallax;
using namespace parallax::io;
using Joints = JointCommandWriter::Joints;

JointCommandWriter::Config denso_config(Codec codec) {
  JointCommandWriter::Config c;
  c.codec = codec;
  const auto arm = robot::denso_vp6242<double>();
  c.limits = {arm.lower(), arm.upper(), arm.max_velocity(), Joints::Constant(4.0)};
  return c;
}

Joints home() { return (Joints() << 0, 0, 2.3, 0, 0.8, 0).finished(); }

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// 100 ticks at 125 Hz in real time, each packet received and decoded: all arrive, in order,
// with the positions the writer says it sent, and the mean interval is the period.
TEST(JointCommandWriter, LoopbackDeliversEveryPacketInOrderAtTheRate) {
  for (Codec codec : {Codec::raw, Codec::framed, Codec::bcap}) {
    UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
    JointCommandWriter w(denso_config(codec), home(),
                         UdpSocket::connect("127.0.0.1", rx.local_port()));
    const auto period = std::chrono::nanoseconds(8'000'000);
    auto next = std::chrono::steady_clock::now();
    std::int64_t first = 0, last = 0;
    std::uint8_t b[framed::kMaxPacketSize];
    for (int k = 1; k <= 100; ++k) {
      next += period;
      std::this_thread::sleep_until(next);
      const std::int64_t t = now_ns();
      w.command_velocity(Joints::Constant(0.1), t);
      ASSERT_EQ(w.tick(t).io, IoStatus::ok);
      std::size_t n = 0;
      ASSERT_EQ(rx.receive(b, sizeof b, &n, 1000), IoStatus::ok);
      const std::int64_t arrived = now_ns();
      if (k == 1) first = arrived;
      last = arrived;
      double q[9];
      if (codec == Codec::raw) {
        ASSERT_EQ(raw::decode(b, n, q, 6), WireStatus::ok);
      } else if (codec == Codec::framed) {
        framed::JointCommand m;
        ASSERT_EQ(framed::decode(b, n, m), WireStatus::ok);
        ASSERT_EQ(m.sequence, static_cast<std::uint32_t>(k));  // in order, none missing
        for (int i = 0; i < 6; ++i) q[i] = m.q[static_cast<std::size_t>(i)];
      } else {
        bcap::SlvMove m;
        ASSERT_EQ(bcap::decode_slv_move(b, n, m), WireStatus::ok);
        ASSERT_EQ(m.serial, k);
        for (int i = 0; i < 6; ++i) q[i] = m.joints_deg[i] * M_PI / 180;  // b-CAP is in degrees
      }
      for (int i = 0; i < 6; ++i)
        ASSERT_NEAR(q[i], w.position()(i), 1e-12) << static_cast<int>(codec);
    }
    // sleep_until keeps the mean; 15 % allows a loaded CI machine's late wake-ups.
    const double mean_ms = 1e-6 * static_cast<double>(last - first) / 99;
    EXPECT_NEAR(mean_ms, 8.0, 1.2) << static_cast<int>(codec);
  }
}

// Simulated time: a command at t0, ticks every 8 ms; the first tick that reports the watchdog
// is after the 50 ms timeout and no more than one period after it; then the arm brakes to a
// hold within the acceleration limit.
TEST(JointCommandWriter, WatchdogFiresWithinOnePeriodOfItsTimeoutAndHolds) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  const auto cfg = denso_config(Codec::framed);
  JointCommandWriter w(cfg, home(), UdpSocket::connect("127.0.0.1", rx.local_port()));
  const std::int64_t t0 = 1'000'000'000, period = 8'000'000, timeout = 50'000'000;
  w.command_velocity(Joints::Constant(0.5), t0);
  std::int64_t fired = -1;
  Joints prev = Joints::Zero();
  for (int k = 1; k <= 200; ++k) {
    const std::int64_t t = t0 + k * period;
    const TickResult r = w.tick(t);
    if (r.motion == Status::stale_input && fired < 0) fired = t;
    EXPECT_LE(((w.velocity() - prev) / cfg.period).cwiseAbs().maxCoeff(), 4.0 + 1e-9);
    prev = w.velocity();
  }
  ASSERT_GT(fired, 0);
  EXPECT_GT(fired - t0, timeout);
  EXPECT_LE(fired - t0, timeout + period);
  EXPECT_LT(w.velocity().norm(), 1e-12);  // held
  EXPECT_GT(w.stats().watchdog_ticks, 100);
}

// `advance` is `tick` without the send — the same positions, velocities and watchdog,
// tick for tick, and nothing sent (the b-CAP session sends the position itself).
TEST(JointCommandWriter, AdvanceMovesAsTickDoesAndSendsNothing) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  const auto cfg = denso_config(Codec::framed);
  JointCommandWriter ticking(cfg, home(), UdpSocket::connect("127.0.0.1", rx.local_port()));
  JointCommandWriter advancing(cfg, home(), UdpSocket());
  const std::int64_t t0 = 1'000'000'000, period = 8'000'000;
  for (int k = 1; k <= 100; ++k) {
    const std::int64_t t = t0 + k * period;
    if (k <= 40) {  // then no command: both watchdogs brake to a hold
      const Joints qd = Joints::Constant(0.3 * std::sin(0.1 * k));
      ticking.command_velocity(qd, t - 1000);
      advancing.command_velocity(qd, t - 1000);
    }
    const TickResult a = ticking.tick(t);
    const TickResult b = advancing.advance(t);
    ASSERT_EQ(a.motion, b.motion) << "tick " << k;
    ASSERT_EQ(ticking.position(), advancing.position()) << "tick " << k;
    ASSERT_EQ(ticking.velocity(), advancing.velocity()) << "tick " << k;
  }
  EXPECT_EQ(ticking.stats().sent, 100);
  EXPECT_EQ(advancing.stats().sent, 0);
  EXPECT_EQ(advancing.stats().send_failures, 0);
  EXPECT_EQ(advancing.stats().watchdog_ticks, ticking.stats().watchdog_ticks);
  EXPECT_GT(advancing.stats().watchdog_ticks, 0);
}

// 10⁴ random commands (huge, NaN, inf, position jumps): never a non-finite or out-of-range
// position sent, never faster than the velocity limit.
TEST(JointCommandWriter, LimitsHoldAndNothingNonFiniteIsEverSent) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  const auto cfg = denso_config(Codec::raw);
  JointCommandWriter w(cfg, home(), UdpSocket::connect("127.0.0.1", rx.local_port()));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const double nasty[] = {std::nan(""), INFINITY, -INFINITY, 1e300, -1e300, 0.0};
  std::uint8_t b[64];
  Joints last = home();
  int non_finite_reported = 0;
  for (int k = 0; k < 10000; ++k) {
    Joints c;
    for (int i = 0; i < 6; ++i) c(i) = (k % 7 == 0) ? nasty[(k / 7 + i) % 6] : 20 * u(rng);
    const std::int64_t t = 1'000'000'000LL + 8'000'000LL * k;
    if (k % 2)
      w.command_velocity(c, t);
    else
      w.command_position(c, t);
    const TickResult r = w.tick(t);
    non_finite_reported += r.motion == Status::non_finite_input;
    std::size_t n = 0;
    ASSERT_EQ(rx.receive(b, sizeof b, &n, 1000), IoStatus::ok);
    double q[6];
    ASSERT_EQ(raw::decode(b, n, q, 6), WireStatus::ok) << "a non-finite value was sent";
    for (int i = 0; i < 6; ++i) {
      ASSERT_GE(q[i], cfg.limits.lower(i));
      ASSERT_LE(q[i], cfg.limits.upper(i));
      ASSERT_LE(std::abs(q[i] - last(i)), cfg.limits.max_velocity(i) * cfg.period + 1e-12);
      last(i) = q[i];
    }
  }
  EXPECT_GT(non_finite_reported, 100);
  EXPECT_GT(w.stats().non_finite_commands, 100);
}

TEST(JointCommandWriter, BadConfigurationThrowsNamingIt) {
  auto make = [](JointCommandWriter::Config c, Joints q) {
    UdpSocket s = UdpSocket::bind("127.0.0.1", 0);
    JointCommandWriter w(c, q, std::move(s));
  };
  auto c = denso_config(Codec::bcap);
  c.bcap_joints = 7;
  try {
    make(c, home());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("bcap_joints"), std::string::npos);
  }
  c = denso_config(Codec::raw);
  c.period = 0;
  EXPECT_THROW(make(c, home()), std::invalid_argument);
  c = denso_config(Codec::raw);
  Joints out = home();
  out(2) = 0.0;  // J3 below its 20° lower limit
  try {
    make(c, out);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("measured position"), std::string::npos);
  }
}

}  // namespace

namespace {

// Any joint count: a 7-joint writer (the 7-joint arm's URDF limits, typed here)
// sends 7 values as raw doubles and framed packets, and 7 joints plus a 0 in an 8-joint b-CAP
// slvMove; b-CAP with 6 joints is refused at construction.
TEST(JointCommandWriter, SevenJointsGoOutOnEveryCodec) {
  using W7 = BasicJointCommandWriter<7>;
  W7::Config c;
  c.limits = {W7::Joints::Constant(-2.0), W7::Joints::Constant(2.0), W7::Joints::Constant(1.5),
              W7::Joints::Constant(4.0)};
  const W7::Joints q0 = (W7::Joints() << 0.1, 0.6, -0.2, -1.3, 0.3, 0.9, -0.4).finished();
  for (Codec codec : {Codec::raw, Codec::framed, Codec::bcap}) {
    c.codec = codec;
    UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
    W7 w(c, q0, UdpSocket::connect("127.0.0.1", rx.local_port()));
    w.command_velocity(W7::Joints::Constant(0.2), 0);
    ASSERT_EQ(w.tick(0).io, IoStatus::ok);
    ASSERT_EQ(w.tick(8'000'000).io, IoStatus::ok);
    std::uint8_t b[framed::kMaxPacketSize];
    std::size_t n = 0;
    ASSERT_EQ(rx.receive(b, sizeof b, &n, 1000), IoStatus::ok);
    ASSERT_EQ(rx.receive(b, sizeof b, &n, 1000), IoStatus::ok);
    double q[9] = {};
    if (codec == Codec::raw) {
      EXPECT_EQ(n, 7 * sizeof(double));
      ASSERT_EQ(raw::decode(b, n, q, 7), WireStatus::ok);
    } else if (codec == Codec::framed) {
      framed::JointCommand m;
      ASSERT_EQ(framed::decode(b, n, m), WireStatus::ok);
      EXPECT_EQ(m.count, 7u);
      for (int i = 0; i < 7; ++i) q[i] = m.q[static_cast<std::size_t>(i)];
    } else {
      bcap::SlvMove m;
      ASSERT_EQ(bcap::decode_slv_move(b, n, m), WireStatus::ok);
      EXPECT_EQ(m.count, std::size_t(8));
      EXPECT_EQ(m.joints_deg[7], 0.0);
      for (int i = 0; i < 7; ++i) q[i] = m.joints_deg[i] * M_PI / 180;
    }
    for (int i = 0; i < 7; ++i)
      EXPECT_NEAR(q[i], w.position()(i), 1e-12) << static_cast<int>(codec) << " joint " << i;
    EXPECT_GT(w.position()(6), q0(6));  // it moved
  }
  c.codec = Codec::bcap;
  c.bcap_joints = 6;
  UdpSocket s = UdpSocket::bind("127.0.0.1", 0);
  EXPECT_THROW(W7(c, q0, UdpSocket::connect("127.0.0.1", s.local_port())), std::invalid_argument);
}

/// A protocol of this test only: one ASCII line per packet, "seq q1 q2 … qN\n" with the joints
/// in millidegrees as integers — the kind of text protocol a lab's own controller bridge speaks.
struct MilliDegreeText {
  static constexpr const char* kName = "mdeg-text";
  static constexpr std::size_t kMaxPacketSize = 16 + 16 * 13;
  unsigned sequence = 0;
  void validate(int joints) const {
    if (joints < 1 || joints > 16) throw std::invalid_argument("MilliDegreeText: 1 to 16 joints");
  }
  WireStatus encode(const double* q, int joints, std::int64_t, std::uint8_t* out, std::size_t cap,
                    std::size_t* n) noexcept {
    char* p = reinterpret_cast<char*>(out);
    int len = std::snprintf(p, cap, "%u", ++sequence);
    for (int i = 0; i < joints && len > 0 && static_cast<std::size_t>(len) < cap; ++i)
      len += std::snprintf(p + len, cap - static_cast<std::size_t>(len), " %ld",
                           std::lround(q[i] * 180000.0 / M_PI));
    if (len <= 0 || static_cast<std::size_t>(len) + 1 >= cap) return WireStatus::buffer_too_small;
    p[len++] = '\n';
    *n = static_cast<std::size_t>(len);
    return WireStatus::ok;
  }
};

// The generic writer streams a codec it has never seen: every packet arrives as the codec
// wrote it, the joints those the writer integrated, the sequence counting up.
TEST(JointWriter, StreamsATestLocalCodec) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  JointWriter<MilliDegreeText, 6>::Config c;
  const auto arm = robot::denso_vp6242<double>();
  c.limits = {arm.lower(), arm.upper(), arm.max_velocity(), Joints::Constant(4.0)};
  JointWriter<MilliDegreeText, 6> w(c, home(), UdpSocket::connect("127.0.0.1", rx.local_port()));
  const std::int64_t t0 = now_ns();
  for (int k = 1; k <= 20; ++k) {
    const std::int64_t t = t0 + k * 8'000'000;
    w.command_velocity((Joints() << 0.1, 0, 0, 0, 0, -0.1).finished(), t);
    const TickResult r = w.tick(t);
    ASSERT_EQ(r.io, IoStatus::ok);
    std::uint8_t buf[512];
    std::size_t got = 0;
    ASSERT_EQ(rx.receive(buf, sizeof buf - 1, &got, 200), IoStatus::ok);
    buf[got] = 0;
    unsigned seq = 0;
    long mdeg[6];
    ASSERT_EQ(std::sscanf(reinterpret_cast<const char*>(buf), "%u %ld %ld %ld %ld %ld %ld", &seq,
                          &mdeg[0], &mdeg[1], &mdeg[2], &mdeg[3], &mdeg[4], &mdeg[5]),
              7);
    EXPECT_EQ(seq, static_cast<unsigned>(k));
    for (int i = 0; i < 6; ++i)
      EXPECT_EQ(mdeg[i], std::lround(w.position()(i) * 180000.0 / M_PI)) << "joint " << i;
  }
  EXPECT_GT(w.position()(0), home()(0));  // it moved as commanded
  EXPECT_EQ(w.codec().sequence, 20u);
  EXPECT_STREQ(MilliDegreeText::kName, "mdeg-text");
}

}  // namespace
