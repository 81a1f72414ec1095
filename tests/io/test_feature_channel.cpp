// The feature channel: the sequence gate, and sender → lossy relay → receiver on
// loopback, where the receiver must never act on an older packet than one it acted on.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "parallax/io/feature_channel.hpp"

namespace {

using namespace parallax::io;

TEST(SequenceGate, AcceptsOnlyNewerNotLatePackets) {
  SequenceGate g(50'000'000);  // 50 ms
  Rejection why{};
  EXPECT_TRUE(g.admit(10, 0, 1'000'000, &why));
  EXPECT_FALSE(g.admit(10, 0, 1'000'000, &why));
  EXPECT_EQ(why, Rejection::duplicate);
  EXPECT_FALSE(g.admit(9, 0, 1'000'000, &why));
  EXPECT_EQ(why, Rejection::reordered);
  EXPECT_TRUE(g.admit(12, 0, 2'000'000, &why));    // a gap (11 lost) is fine
  EXPECT_FALSE(g.admit(13, 0, 60'000'000, &why));  // captured 60 ms ago
  EXPECT_EQ(why, Rejection::late);
  EXPECT_EQ(g.newest_sequence(), 12u);  // a rejected packet changes nothing
  EXPECT_THROW(SequenceGate(0), std::invalid_argument);
}

TEST(SequenceGate, SequenceNumbersWrapAround) {
  SequenceGate g;
  Rejection why{};
  ASSERT_TRUE(g.admit(0xFFFFFFFEu, 0, 0, &why));
  EXPECT_TRUE(g.admit(0xFFFFFFFFu, 0, 0, &why));
  EXPECT_TRUE(g.admit(0u, 0, 0, &why));  // 0 follows 2³² − 1
  EXPECT_TRUE(g.admit(5u, 0, 0, &why));
  EXPECT_FALSE(g.admit(0xFFFFFFFFu, 0, 0, &why));  // from before the wrap: older
  EXPECT_EQ(why, Rejection::reordered);
  EXPECT_FALSE(g.admit(5u + 0x80000000u, 0, 0, &why));  // half the circle away: treated as older
}

// The vision side sends 3000 feature sets; a relay between it and the robot side drops 10 %,
// duplicates 10 %, holds 20 % back behind the next packet (reordering) and corrupts 2 %. The
// receiver is polled after every relay step: the sequence it acts on never goes back, every
// datagram is counted once as accepted or as rejected with a reason, and each reason occurs.
TEST(FeatureChannel, ThroughALossyRelayTheReceiverNeverActsOnAnOlderPacket) {
  FeatureReceiver rx("127.0.0.1", 0, 1'000'000'000);
  UdpSocket relay_in = UdpSocket::bind("127.0.0.1", 0);
  UdpSocket relay_out = UdpSocket::connect("127.0.0.1", rx.port());
  FeatureSender tx("127.0.0.1", relay_in.local_port());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::uint8_t> held;
  std::uint8_t b[framed::kMaxPacketSize];
  long forwarded = 0;
  std::uint32_t acted = 0;
  long acted_count = 0;
  auto forward = [&](const std::uint8_t* p, std::size_t n) {
    ASSERT_EQ(relay_out.send(p, n, 100), IoStatus::ok);
    ++forwarded;
  };
  auto check_receiver = [&](std::int64_t now) {
    // 2 ms for the first datagram: one that arrives later is read by the next poll.
    const int got = rx.poll(2, now);
    if (got > 0) {
      ASSERT_GT(rx.latest().sequence, acted) << "acted on an older packet";
      acted = rx.latest().sequence;
      acted_count += got;
    }
  };
  for (int k = 0; k < 3000; ++k) {
    const std::int64_t now = 1'000'000'000LL + 1'000'000LL * k;
    framed::StereoPixels m;
    m.count = 4;
    m.capture_ns = static_cast<std::uint64_t>(now);
    for (std::uint32_t i = 0; i < 4; ++i) m.px[i] = {100.0 + i, 200.0 + k * 0.01, 90.0, 200.0};
    ASSERT_EQ(tx.send(m, now), IoStatus::ok);
    std::size_t n = 0;
    ASSERT_EQ(relay_in.receive(b, sizeof b, &n, 1000), IoStatus::ok);
    const double r = u(rng);
    if (r < 0.10) {
      // dropped
    } else if (r < 0.20) {
      forward(b, n);
      forward(b, n);  // duplicated
    } else if (r < 0.40 && held.empty()) {
      held.assign(b, b + n);  // sent after the next one
      continue;
    } else if (r < 0.42) {
      b[30] ^= 0x10;  // corrupted: the CRC no longer matches
      forward(b, n);
    } else {
      forward(b, n);
    }
    if (!held.empty()) {
      forward(held.data(), held.size());
      held.clear();
    }
    check_receiver(now);
  }
  check_receiver(4'000'000'000LL);
  check_receiver(4'000'000'000LL);  // anything still in flight
  long rejected = 0;
  for (int r = 0; r < static_cast<int>(Rejection::count_); ++r)
    rejected += rx.rejected(static_cast<Rejection>(r));
  EXPECT_EQ(rx.accepted() + rejected, forwarded);  // nothing lost on loopback, nothing twice
  EXPECT_EQ(rx.accepted(), acted_count);
  EXPECT_GT(rx.rejected(Rejection::duplicate), 100);
  EXPECT_GT(rx.rejected(Rejection::reordered), 100);
  EXPECT_GT(rx.rejected(Rejection::malformed), 10);
  EXPECT_GT(rx.accepted(), 1500);
}

TEST(FeatureChannel, LatePacketsAreRejectedAndTheAgeFeedsTheWatchdog) {
  FeatureReceiver rx("127.0.0.1", 0, 50'000'000);  // 50 ms
  FeatureSender tx("127.0.0.1", rx.port());
  EXPECT_FALSE(rx.has_features());
  EXPECT_EQ(rx.age_s(0), std::numeric_limits<double>::infinity());
  framed::StereoPixels m;
  m.capture_ns = 1'000'000'000;
  ASSERT_EQ(tx.send(m, 1'010'000'000), IoStatus::ok);
  EXPECT_EQ(rx.poll(1000, 1'020'000'000), 1);  // 20 ms old: fine
  EXPECT_NEAR(rx.age_s(1'030'000'000), 0.030, 1e-12);
  m.capture_ns = 1'100'000'000;
  ASSERT_EQ(tx.send(m, 1'200'000'000), IoStatus::ok);
  EXPECT_EQ(rx.poll(1000, 1'200'000'000), 0);  // 100 ms old: late
  EXPECT_EQ(rx.rejected(Rejection::late), 1);
  EXPECT_EQ(rx.last_rejection(), Rejection::late);
  // A NaN never leaves the sender.
  m.px[0][0] = std::nan("");
  EXPECT_EQ(tx.send(m, 1'300'000'000), IoStatus::error);
  EXPECT_EQ(tx.last_wire_status(), WireStatus::non_finite);
}

}  // namespace
