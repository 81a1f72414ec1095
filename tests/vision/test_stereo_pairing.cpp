// Stereo frame pairing by capture time: two free-running cameras with a phase offset, a rate
// difference (drift), jitter and dropped frames; every pair within the tolerance and made of
// the frames the truth pairs, every unpaired frame counted (allocation: test_alloc_vision.cpp).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "parallax/vision/stereo_pairing.hpp"

namespace {

using namespace parallax::vision;

struct Shot {
  std::int64_t t;
  int k;  // the frame's own number
};

// Frames of one camera: period T·(1 + ppm·1e-6), offset, uniform jitter ±j, some dropped.
std::vector<Shot> camera(int n, double period_ns, double ppm, double offset_ns, double jitter_ns,
                         const std::vector<int>& dropped, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter_ns, jitter_ns);
  std::vector<Shot> out;
  for (int k = 0; k < n; ++k) {
    const double t = offset_ns + k * period_ns * (1 + ppm * 1e-6) + u(rng);
    bool drop = false;
    for (int d : dropped) drop = drop || d == k;
    if (!drop) out.push_back({static_cast<std::int64_t>(t), k});
  }
  return out;
}

// Feeds both cameras in arrival order (each frame arrives at its capture time) and collects
// the pairs.
std::vector<StereoPair<int>> run(StereoPairer<int>& p, const std::vector<Shot>& l,
                                 const std::vector<Shot>& r) {
  std::vector<StereoPair<int>> pairs;
  std::size_t i = 0, j = 0;
  while (i < l.size() || j < r.size()) {
    const bool left = j >= r.size() || (i < l.size() && l[i].t <= r[j].t);
    const Shot s = left ? l[i++] : r[j++];
    EXPECT_TRUE(p.push(left ? Side::left : Side::right, s.t, s.k));
    StereoPair<int> out;
    while (p.pop(out)) pairs.push_back(out);
  }
  return pairs;
}

// 30 Hz cameras 9 ms apart, the right one 200 ppm fast (its phase drifts 2 ms over 10 s),
// ±1 ms jitter, a few frames lost on either side: with the default tolerance (16.7 ms) every
// frame whose nearest partner exists pairs with it, and the lost frames' partners are dropped.
TEST(StereoPairing, FreeRunningCamerasPairWithTheirNearestFrame) {
  const double period = 1e9 / 30;
  const std::vector<Shot> l = camera(300, period, 0, 0, 1e6, {17, 140}, 1);
  const std::vector<Shot> r = camera(300, period, 200, 9e6, 1e6, {60, 61, 250}, 2);
  StereoPairer<int> p = StereoPairer<int>::for_frame_rate(30);
  EXPECT_EQ(p.tolerance_ns(), 16'666'666);
  const std::vector<StereoPair<int>> pairs = run(p, l, r);
  // Frame k pairs with frame k (the offset stays below half a period), except where one of
  // the two was lost.
  ASSERT_EQ(pairs.size(), 300u - 5u);
  for (const StereoPair<int>& s : pairs) {
    EXPECT_EQ(s.left, s.right);
    EXPECT_LE(std::abs(s.left_ns - s.right_ns), p.tolerance_ns());
    EXPECT_EQ(s.capture_ns, std::max(s.left_ns, s.right_ns));
  }
  const PairingStats& st = p.stats();
  EXPECT_EQ(st.pairs, 295);
  EXPECT_EQ(st.dropped_left, 3);   // the partners of the right frames lost
  EXPECT_EQ(st.dropped_right, 2);  // ... and of the left frames lost
  EXPECT_EQ(p.waiting(Side::left) + p.waiting(Side::right), 0u);
  // The skew is the offset plus the drift: 9 ms growing to 9 + 300 · 33.3 ms · 200e-6 = 11 ms,
  // jitter ±2 ms on top.
  EXPECT_GT(st.mean_skew_ns(), 9e6);
  EXPECT_LT(st.mean_skew_ns(), 11e6);
  EXPECT_LE(st.max_skew_ns, static_cast<std::int64_t>(13e6));
}

// A tolerance below the cameras' offset refuses every pair: nothing is mixed, all is counted.
TEST(StereoPairing, FramesFartherThanTheToleranceAreDroppedNotMixed) {
  const double period = 1e9 / 30;
  const std::vector<Shot> l = camera(100, period, 0, 0, 0, {}, 1);
  const std::vector<Shot> r = camera(100, period, 0, 12e6, 0, {}, 2);
  StereoPairer<int> p(5'000'000);
  EXPECT_TRUE(run(p, l, r).empty());
  EXPECT_EQ(p.stats().pairs, 0);
  EXPECT_EQ(p.stats().dropped_left + p.stats().dropped_right +
                static_cast<long>(p.waiting(Side::left) + p.waiting(Side::right)),
            200);
}

// A camera that stops delivering: the other's frames wait in a bounded ring, the oldest
// dropped; when it comes back, pairing resumes.
TEST(StereoPairing, ASilentCameraHoldsABoundedNumberOfFrames) {
  const double period = 1e9 / 30;
  std::vector<int> gap;
  for (int k = 30; k < 90; ++k) gap.push_back(k);
  const std::vector<Shot> l = camera(120, period, 0, 0, 0, {}, 1);
  const std::vector<Shot> r = camera(120, period, 0, 3e6, 0, gap, 2);
  StereoPairer<int, 8> p = StereoPairer<int, 8>(16'000'000);
  std::vector<StereoPair<int>> pairs;
  std::size_t i = 0, j = 0;
  std::size_t most_waiting = 0;
  while (i < l.size() || j < r.size()) {
    const bool left = j >= r.size() || (i < l.size() && l[i].t <= r[j].t);
    const Shot s = left ? l[i++] : r[j++];
    p.push(left ? Side::left : Side::right, s.t, s.k);
    most_waiting = std::max(most_waiting, p.waiting(Side::left));
    StereoPair<int> out;
    while (p.pop(out)) pairs.push_back(out);
  }
  EXPECT_EQ(most_waiting, 8u);
  EXPECT_EQ(pairs.size(), 60u);
  for (const StereoPair<int>& s : pairs) EXPECT_EQ(s.left, s.right);
  EXPECT_EQ(p.stats().dropped_left, 60);
}

TEST(StereoPairing, RefusesFramesOutOfOrderAndBadTolerances) {
  StereoPairer<int> p(1000);
  EXPECT_TRUE(p.push(Side::left, 5000, 1));
  EXPECT_FALSE(p.push(Side::left, 4000, 2));  // older than the last left frame
  EXPECT_TRUE(p.push(Side::right, 3000, 3));  // each camera has its own order
  EXPECT_EQ(p.stats().out_of_order, 1);
  EXPECT_THROW(StereoPairer<int>(0), std::invalid_argument);
  EXPECT_THROW(StereoPairer<int>::for_frame_rate(0), std::invalid_argument);
  EXPECT_THROW(StereoPairer<int>::for_frame_rate(std::nan("")), std::invalid_argument);
}

}  // namespace
