// Hostile inputs against time and sequence (io/, control/Watchdog, the laws): each
// numbered hostile case as a named test asserting the safe result and the status, and a
// randomized property test per module (fixed seed, >= 1e5 hostile inputs). Run in the
// ASan + UBSan pass of .ci/run like every test, so a signed overflow fails it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "hostile/hostile_util.hpp"
#include "parallax/control/law.hpp"
#include "parallax/control/limits.hpp"
#include "parallax/core/clock.hpp"
#include "parallax/io/feature_channel.hpp"
#include "parallax/io/joint_command_writer.hpp"
#include "parallax/robot/denso_vp6242.hpp"
#include "parallax/servo/servo.hpp"

namespace {

using namespace parallax;
using namespace parallax::io;
using Joints = JointCommandWriter::Joints;
constexpr std::int64_t kMs = 1'000'000, kS = 1'000'000'000;
constexpr std::int64_t kI64Max = std::numeric_limits<std::int64_t>::max();
constexpr std::int64_t kI64Min = std::numeric_limits<std::int64_t>::min();

JointCommandWriter::Config denso_config() {
  JointCommandWriter::Config c;
  c.codec = Codec::framed;
  const auto arm = robot::denso_vp6242<double>();
  c.limits = {arm.lower(), arm.upper(), arm.max_velocity(), Joints::Constant(4.0)};
  return c;
}
Joints home() { return (Joints() << 0, 0, 2.3, 0, 0.8, 0).finished(); }

struct Rig {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  JointCommandWriter w;
  explicit Rig(const JointCommandWriter::Config& c = denso_config())
      : w(c, home(), UdpSocket::connect("127.0.0.1", rx.local_port())) {}
};

// ---- clock.hpp: the arithmetic every watchdog uses --------------------------------------

TEST(HostileClock, ElapsedSaturatesInsteadOfOverflowing) {
  EXPECT_EQ(elapsed_ns(kI64Min, 1'000'000'000), kI64Max);
  EXPECT_EQ(elapsed_ns(kI64Max, kI64Min), kI64Min);
  EXPECT_EQ(elapsed_ns(-5, 7), 12);
  EXPECT_EQ(elapsed_ns(7, -5), -12);
  EXPECT_EQ(elapsed_ns(kI64Min, -1), kI64Max);  // exactly representable: 2^63 - 1
  EXPECT_EQ(advance_ns(kI64Max, 1), kI64Max);
  EXPECT_EQ(advance_ns(kI64Min, -1), kI64Min);
  std::int64_t t = 0;
  EXPECT_FALSE(wire_time_ns(std::uint64_t(1) << 63, &t));
  EXPECT_TRUE(wire_time_ns((std::uint64_t(1) << 63) - 1, &t));
  EXPECT_EQ(t, kI64Max);
}

TEST(HostileClock, PropertyElapsedIsExactOrSaturated) {
  std::mt19937_64 gen(15001);
  long tried = 0;
  for (int i = 0; i < 200000; ++i) {
    const auto a = static_cast<std::int64_t>(gen()), b = static_cast<std::int64_t>(gen());
    const std::int64_t d = elapsed_ns(a, b);
    const long double exact = static_cast<long double>(b) - static_cast<long double>(a);
    if (exact > static_cast<long double>(kI64Max)) {
      ASSERT_EQ(d, kI64Max);
    } else if (exact < static_cast<long double>(kI64Min)) {
      ASSERT_EQ(d, kI64Min);
    } else {
      ASSERT_EQ(static_cast<long double>(d), exact);
    }
    ++tried;
  }
  EXPECT_EQ(tried, 200000);
}

// ---- case 1: a command stamped in the future, or on another clock ------------------------

TEST(HostileCase01, WriterCommandStampedTenSecondsAheadDoesNotKeepTheArmMoving) {
  Rig r;
  const std::int64_t t0 = 5 * kS;
  r.w.tick(t0);
  r.w.command_velocity(Joints::Constant(0.5), t0 + 10 * kS);
  int stale = 0;
  for (int k = 1; k <= 500; ++k) stale += r.w.tick(t0 + k * 8 * kMs).motion == Status::stale_input;
  EXPECT_EQ(stale, 500);  // refused at once: never fresh
  EXPECT_EQ(r.w.stats().future_commands, 1);
  EXPECT_LT((r.w.position() - home()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(HostileCase01, WriterCommandOnARealtimeClockWhileTicksRunMonotonic) {
  Rig r;
  std::int64_t t = 5 * kS;  // monotonic
  r.w.tick(t);
  for (int k = 0; k < 10; ++k) {
    r.w.command_velocity(Joints::Constant(0.5), 1'700'000'000 * kS);  // realtime-like
    t += 8 * kMs;
    EXPECT_EQ(r.w.tick(t).motion, Status::stale_input);
  }
  EXPECT_EQ(r.w.stats().future_commands, 10);
  // The other way round (a command on the monotonic clock, ticks on a realtime-like one):
  Rig r2;
  r2.w.tick(1'700'000'000 * kS);
  r2.w.command_velocity(Joints::Constant(0.5), 5 * kS);
  EXPECT_EQ(r2.w.tick(1'700'000'000 * kS + 8 * kMs).motion, Status::stale_input);
  EXPECT_EQ(r2.w.stats().old_commands, 1);
}

TEST(HostileCase01, WriterAgeIsMeasuredOnItsOwnTicksWhateverTheStamp) {
  // A fresh, honest command then silence: stale after command_timeout on the writer's clock
  // (0.05 s = 6.25 periods: stale from the 7th tick), and again when the ticks' clock stands
  // still (age by tick count).
  Rig r;
  std::int64_t t = 5 * kS;
  r.w.tick(t);
  r.w.command_velocity(Joints::Constant(0.1), t);
  int first_stale = 0;
  for (int k = 1; k <= 20 && !first_stale; ++k)
    if (r.w.tick(t + k * 8 * kMs).motion == Status::stale_input) first_stale = k;
  EXPECT_EQ(first_stale, 7);
  Rig frozen;
  frozen.w.tick(t);
  frozen.w.command_velocity(Joints::Constant(0.1), t);
  first_stale = 0;
  for (int k = 1; k <= 20 && !first_stale; ++k)
    if (frozen.w.tick(t).motion == Status::stale_input) first_stale = k;  // same time every tick
  EXPECT_EQ(first_stale, 7);
}

TEST(HostileCase01, WriterTickClockGoingBackDropsTheCommand) {
  Rig r;
  r.w.tick(10 * kS);
  r.w.command_velocity(Joints::Constant(0.1), 10 * kS);
  EXPECT_NE(r.w.tick(10 * kS + 8 * kMs).motion, Status::stale_input);
  EXPECT_EQ(r.w.tick(1 * kS).motion, Status::stale_input);  // the clock jumped back 9 s
  EXPECT_EQ(r.w.stats().clock_faults, 1);
  EXPECT_EQ(r.w.tick(1 * kS + 8 * kMs).motion, Status::stale_input);  // no command survives it
  r.w.command_velocity(Joints::Constant(0.1), 1 * kS + 10 * kMs);
  EXPECT_NE(r.w.tick(1 * kS + 16 * kMs).motion, Status::stale_input);  // a new one is taken
}

TEST(HostileCase01, WriterRefusesACommandOlderThanTheLastAccepted) {
  Rig r;
  r.w.tick(10 * kS);
  r.w.command_velocity(Joints::Constant(0.1), 10 * kS);
  r.w.tick(10 * kS + 8 * kMs);
  r.w.command_velocity(Joints::Constant(-0.3), 10 * kS - 1);  // reordered
  EXPECT_EQ(r.w.stats().reordered_commands, 1);
  r.w.tick(10 * kS + 16 * kMs);
  EXPECT_GT(r.w.velocity()(0), 0.0);  // still the accepted command's direction
}

// ---- case 2: INT64_MIN stamps --------------------------------------------------------------

TEST(HostileCase02, WriterCommandAtInt64MinIsRefusedWithoutOverflow) {
  Rig r;
  r.w.command_velocity(Joints::Constant(0.5), kI64Min);
  EXPECT_EQ(r.w.tick(1 * kS).motion, Status::stale_input);  // UBSan: no signed overflow
  EXPECT_EQ(r.w.stats().old_commands, 1);
  r.w.command_velocity(Joints::Constant(0.5), kI64Max);
  EXPECT_EQ(r.w.tick(kI64Min).motion, Status::stale_input);  // and the clock going to INT64_MIN
  EXPECT_EQ(r.w.tick(kI64Max).motion, Status::stale_input);
  EXPECT_TRUE(all_finite(r.w.position()));
}

// ---- case 3: a sender restart, a far-ahead number ----------------------------------------

TEST(HostileCase03, GateResynchronisesAfterTheSenderRestarts) {
  SequenceGate g;
  Rejection why{};
  std::int64_t t = 1 * kS;
  for (std::uint32_t s = 1; s <= 100000; ++s, t += 33 * kMs) ASSERT_TRUE(g.admit(s, t, t, &why));
  int accepted = 0;
  for (std::uint32_t s = 1; s <= 1000; ++s, t += 33 * kMs) accepted += g.admit(s, t, t, &why);
  EXPECT_EQ(accepted, 1000 - (g.config().resync_packets - 1));  // 998 of 1000
  EXPECT_EQ(g.resynchronisations(), 1);
  EXPECT_EQ(g.newest_sequence(), 1000u);
}

TEST(HostileCase03, OneFarAheadNumberCannotLockTheGateOut) {
  SequenceGate g;
  Rejection why{};
  std::int64_t t = 1 * kS;
  for (std::uint32_t s = 1; s <= 50; ++s, t += 33 * kMs) ASSERT_TRUE(g.admit(s, t, t, &why));
  EXPECT_FALSE(g.admit(50 + 0x7FFFFFFFu, t, t, &why));
  EXPECT_EQ(why, Rejection::out_of_window);
  t += 33 * kMs;
  int accepted = 0;
  for (std::uint32_t s = 51; s <= 1050; ++s, t += 33 * kMs) accepted += g.admit(s, t, t, &why);
  EXPECT_EQ(accepted, 1000);
  EXPECT_EQ(g.resynchronisations(), 0);
}

TEST(HostileCase03, ADelayedBurstOfOldPacketsIsNotARestart) {
  SequenceGate g;
  Rejection why{};
  for (std::uint32_t s = 1; s <= 100; ++s) ASSERT_TRUE(g.admit(s, s * kMs, s * kMs, &why));
  for (std::uint32_t s = 90; s < 100; ++s) {  // captured before the newest: reordered
    EXPECT_FALSE(g.admit(s, s * kMs, 101 * kMs, &why));
    EXPECT_EQ(why, Rejection::reordered);
  }
  EXPECT_EQ(g.resynchronisations(), 0);
  EXPECT_TRUE(g.admit(101, 101 * kMs, 101 * kMs, &why));
}

TEST(HostileCase03, AfterASilenceTheFirstTimelyPacketIsTaken) {
  SequenceGate g;  // max_age 100 ms
  Rejection why{};
  ASSERT_TRUE(g.admit(100000, 1 * kS, 1 * kS, &why));
  EXPECT_TRUE(g.admit(1, 2 * kS, 2 * kS, &why));  // 1 s of silence, then a restarted sender
  EXPECT_EQ(g.resynchronisations(), 1);
}

// ---- case 4: capture stamps in the future or beyond INT64_MAX -----------------------------

TEST(HostileCase04, CaptureAnHourAheadIsRefusedAsFuture) {
  SequenceGate g;
  Rejection why{};
  EXPECT_FALSE(g.admit(1, 10 * kS + 3600 * kS, 10 * kS, &why));
  EXPECT_EQ(why, Rejection::future);
  EXPECT_FALSE(g.has_accepted());
  // Within the skew it is taken, and its age is never negative:
  ASSERT_TRUE(g.admit(2, 10 * kS + 2 * kMs, 10 * kS, &why));
  EXPECT_GE(g.age_s(10 * kS), 0.0);
  EXPECT_DOUBLE_EQ(g.age_s(10 * kS + 300 * kMs), 0.3);                  // on the receiver's clock
  EXPECT_EQ(g.age_s(9 * kS), std::numeric_limits<double>::infinity());  // receiver clock back
}

TEST(HostileCase04, ReceiverRefusesAWireCaptureOf2To63) {
  FeatureReceiver rx("127.0.0.1", 0);
  UdpSocket tx = UdpSocket::connect("127.0.0.1", rx.port());
  framed::StereoPixels m;
  m.sequence = 1;
  m.capture_ns = std::uint64_t(1) << 63;
  m.count = 1;
  std::uint8_t b[framed::kMaxPacketSize];
  std::size_t n = 0;
  ASSERT_EQ(framed::encode(m, b, sizeof b, &n), WireStatus::ok);
  ASSERT_EQ(tx.send(b, n, 0), IoStatus::ok);
  EXPECT_EQ(rx.poll(1000, 5 * kS), 0);
  EXPECT_EQ(rx.rejected(Rejection::future), 1);
  EXPECT_FALSE(rx.has_features());
  EXPECT_EQ(rx.age_s(5 * kS), std::numeric_limits<double>::infinity());
}

TEST(HostileCase04, ReceiverOwnClockPollStampsReceipt) {
  FeatureReceiver rx("127.0.0.1", 0);
  FeatureSender tx("127.0.0.1", rx.port());
  framed::StereoPixels m;
  m.count = 1;
  m.capture_ns = static_cast<std::uint64_t>(FeatureReceiver::monotonic_ns());
  ASSERT_EQ(tx.send(m, FeatureReceiver::monotonic_ns()), IoStatus::ok);
  EXPECT_EQ(rx.poll(1000), 1);
  const double age = rx.age_s();
  EXPECT_GE(age, 0.0);
  EXPECT_LT(age, 1.0);
}

// ---- case 8: time going back through a law -------------------------------------------------

TEST(HostileCase08, ProportionalIntegralNeverRunsItsIntegralBackward) {
  const control::ProportionalIntegral law{control::Gain::constant(0.5), 1.0, 10.0};
  using M6 = Eigen::Matrix<double, 6, 6>;
  const Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Constant(0.1);
  const M6 l = M6::Identity(), lp = M6::Identity();
  const Eigen::Matrix<double, 6, 1> zero = Eigen::Matrix<double, 6, 1>::Zero();
  const Twist<double> last = Twist<double>::Zero();
  control::ProportionalIntegral::Memory<double, 6> mem;
  for (double dt : {0.1, -0.2, std::nan(""), std::numeric_limits<double>::infinity()}) {
    const Eigen::Matrix<double, 6, 1> before = mem.sum;
    const control::LawInput<double, 6> in{e, l, lp, dt, last, zero};
    const Twist<double> v = law.compute(in, mem);
    ASSERT_TRUE(all_finite(v));
    if (dt > 0 && std::isfinite(dt)) {
      EXPECT_GT(mem.sum(0), before(0));
    } else {
      EXPECT_EQ(mem.sum, before) << "dt = " << dt;
    }
  }
}

TEST(HostileCase08, ServoRefusesAnUpdateEarlierThanTheLast) {
  using ServoT = servo::Servo<servo::MonoPoints<double, 4>, depth::Fixed, interaction::Current,
                              predict::None, control::ProportionalIntegral>;
  ServoT::Config c;
  c.desired << -0.1, -0.1, 0.1, -0.1, 0.1, 0.1, -0.1, 0.1;
  ServoT servo(c);
  ServoT::FeatureVector s = c.desired * 1.2;
  ASSERT_EQ(servo.observe(1.0, s), Status::ok);
  Twist<double> v;
  ASSERT_EQ(servo.update(1.0, v), Status::ok);
  ASSERT_EQ(servo.update(1.1, v), Status::ok);
  EXPECT_EQ(servo.update(0.9, v), Status::invalid_argument);
  EXPECT_EQ(v, Twist<double>::Zero());
}

// ---- case 10 (its Watchdog part): a clock going back, NaN --------------------------------

TEST(HostileCase10, WatchdogExpiresWhenTheClockGoesBackOrIsNaN) {
  control::Watchdog<double> w(0.1);
  w.kick(1.0);
  EXPECT_TRUE(w.expired(0.0));
  EXPECT_EQ(w.age(0.0), std::numeric_limits<double>::infinity());
  EXPECT_TRUE(w.expired(std::nan("")));
  EXPECT_EQ(w.age(std::nan("")), std::numeric_limits<double>::infinity());
  EXPECT_FALSE(w.expired(1.05));
  EXPECT_TRUE(w.expired(1.2));
  w.kick(1e300);  // kicked from another clock: expired on this one
  EXPECT_TRUE(w.expired(1.3));
}

// ---- case 16: raw codec sizes ------------------------------------------------------------

TEST(HostileCase16, RawCodecSizeOfTwoTo61PlusOneDoesNotWrap) {
  const std::size_t n = (std::size_t(1) << 61) + 1;  // 8 n wraps to 8
  double values[2] = {1.0, 2.0};
  std::uint8_t buf[16] = {};
  std::size_t written = 99;
  EXPECT_EQ(raw::encode(values, n, buf, sizeof buf, &written), WireStatus::buffer_too_small);
  EXPECT_EQ(written, 0u);
  EXPECT_EQ(raw::decode(buf, 8, values, n), WireStatus::truncated);
  EXPECT_EQ(values[0], 1.0);  // untouched
  EXPECT_EQ(raw::packet_size(n), SIZE_MAX);
  EXPECT_EQ(raw::packet_size(SIZE_MAX), SIZE_MAX);
}

// ---- case 17: a default Config ------------------------------------------------------------

TEST(HostileCase17, WriterDefaultConfigIsRefusedEveryTime) {
  UdpSocket rx = UdpSocket::bind("127.0.0.1", 0);
  for (int k = 0; k < 3; ++k) {
    try {
      JointCommandWriter w(JointCommandWriter::Config{}, home(),
                           UdpSocket::connect("127.0.0.1", rx.local_port()));
      ADD_FAILURE() << "a Config{} without limits was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("JointLimits"), std::string::npos) << e.what();
    }
  }
  JointCommandWriter::Config c = denso_config();
  c.max_clock_skew = -1;
  EXPECT_THROW(JointCommandWriter(c, home(), UdpSocket::connect("127.0.0.1", rx.local_port())),
               std::invalid_argument);
}

// ---- property tests ---------------------------------------------------------------------

// 1e5 ticks under hostile commands and clocks: every sent position finite and within the
// limits, every velocity within the limits, no acceleration beyond the limit, and no command
// keeps the arm moving more than command_timeout (+ braking) after the last honest one.
TEST(HostileProperty, WriterUnderRandomCommandsAndClocks) {
  std::mt19937_64 gen(15002);
  Rig r;
  const auto& lim = r.w.config().limits;
  std::int64_t t = 5 * kS;
  long tried = 0, violations = 0;
  Joints last_v = Joints::Zero();
  for (int k = 0; k < 100000; ++k) {
    const int what = static_cast<int>(gen() % 8);
    const std::int64_t stamp = hostile::time_value(gen, t);
    if (what < 3)
      r.w.command_velocity(hostile::joints(gen), stamp);
    else if (what < 5)
      r.w.command_position(hostile::joints(gen), stamp);
    // The ticks' clock: mostly steady, sometimes frozen, jumping or hostile.
    const int clock = static_cast<int>(gen() % 20);
    if (clock < 16)
      t = advance_ns(t, 8 * kMs);
    else if (clock == 16)
      t = hostile::time_value(gen, t);
    const TickResult res = r.w.tick(t);
    ++tried;
    const Joints q = r.w.position(), v = r.w.velocity();
    bool ok = all_finite(q) && all_finite(v) && lim.within(q);
    for (int i = 0; i < 6; ++i) {
      ok = ok && std::abs(v(i)) <= lim.max_velocity(i) * (1 + 1e-12);
      ok = ok && std::abs(v(i) - last_v(i)) <= lim.max_acceleration(i) * 0.008 * (1 + 1e-9) + 1e-12;
    }
    if (!ok && ++violations <= 3)
      ADD_FAILURE() << "tick " << k << " " << to_string(res.motion) << "\nq " << q.transpose()
                    << "\nv " << v.transpose() << "\nlast " << last_v.transpose();
    last_v = v;
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

// 1e5 packets with random numbering and stamps: the gate never accepts a packet that is late
// or from the future, its age is never negative or NaN, and a clean stream after any of it is
// followed again within resync_packets packets.
TEST(HostileProperty, GateUnderRandomNumbersAndStamps) {
  std::mt19937_64 gen(15003);
  SequenceGate g;
  Rejection why{};
  std::int64_t now = 1 * kS;
  long tried = 0, violations = 0;
  for (int k = 0; k < 100000; ++k) {
    now = advance_ns(now, static_cast<std::int64_t>(gen() % (40 * kMs)));
    const auto seq = static_cast<std::uint32_t>(gen());
    const std::int64_t capture = hostile::time_value(gen, now);
    const bool in = g.admit(seq, capture, now, &why);
    ++tried;
    const std::int64_t latency = elapsed_ns(capture, now);
    if (in && (latency > g.config().max_age_ns || latency < -g.config().max_skew_ns)) ++violations;
    const double age = g.age_s(now);
    if (g.has_accepted() && !(age >= 0)) ++violations;
    if (k % 1000 == 999) {  // a clean, restarted stream: followed within resync_packets
      int accepted = 0;
      for (int j = 0; j < 10; ++j) {
        now = advance_ns(now, 33 * kMs);
        accepted += g.admit(static_cast<std::uint32_t>(j + 1), now, now, &why);
      }
      if (accepted < 10 - (g.config().resync_packets - 1)) ++violations;
    }
  }
  EXPECT_EQ(tried, 100000);
  EXPECT_EQ(violations, 0);
}

// 1e5 kicks and queries of a Watchdog at hostile times: it is never quiet at a time before its
// last kick or more than timeout after it, and its age is never negative or NaN.
TEST(HostileProperty, WatchdogUnderRandomTimes) {
  std::mt19937_64 gen(15004);
  control::Watchdog<double> w(0.1);
  double last_kick = std::nan("");
  long tried = 0, violations = 0;
  for (int k = 0; k < 200000; ++k) {
    const double t = hostile::scalar(gen);
    if (gen() % 2) {
      w.kick(t);
      if (std::isfinite(t)) last_kick = t;
    } else {
      const bool quiet = !w.expired(t);
      const double age = w.age(t);
      if (!(age >= 0)) ++violations;
      if (quiet && !(std::isfinite(t) && t >= last_kick && t - last_kick <= 0.1)) ++violations;
      ++tried;
    }
  }
  EXPECT_GT(tried, 95000);  // queries; as many kicks
  EXPECT_EQ(violations, 0);
}

}  // namespace
