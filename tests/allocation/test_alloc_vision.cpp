// No heap allocation per frame in the marker detector: buffers are sized at
// construction; a frame with markers, one with noise that exhausts the label budget, and a bad
// view all run allocation-free and noexcept. And the simulator's render → detect front end
// (sim::PixelFrontEnd) allocates nothing per frame after the first.
#include <gtest/gtest.h>

#include "allocation/counter.hpp"
#include "parallax/sim/pixel_front_end.hpp"
#include "parallax/vision/markers.hpp"
#include "parallax/vision/stereo_pairing.hpp"

namespace {

using ptest_alloc::allocations_in;

TEST(NoAllocationVision, MarkerDetectionPerFrame) {
  using namespace parallax;
  using namespace parallax::vision;
  Image frame(320, 240, PixelFormat::rgb8, 90);
  const int colours[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {255, 255, 0}};
  for (int i = 0; i < 4; ++i)
    for (int v = 0; v < 240; ++v)
      for (int u = 0; u < 320; ++u)
        if ((u - 60 - 70 * i) * (u - 60 - 70 * i) + (v - 120) * (v - 120) < 100)
          for (int k = 0; k < 3; ++k)
            frame.row(v)[3 * u + k] = static_cast<std::uint8_t>(colours[i][k]);
  Image noise(320, 240, PixelFormat::rgb8, 90);
  for (int v = 0; v < 240; v += 2)
    for (int u = v % 4; u < 320; u += 4) {
      noise.row(v)[3 * u] = 255;
      noise.row(v)[3 * u + 1] = 0;
      noise.row(v)[3 * u + 2] = 0;
    }
  DetectorConfig cfg;
  cfg.max_labels = 1000;
  MarkerDetector det(320, 240, default_markers(), cfg);
  ImageView bad = frame.view();
  bad.stride = 1;
  static_assert(noexcept(det.detect(frame.view())), "detect must be noexcept");
  Status a = Status::invalid_argument, b = Status::ok, c = Status::ok;
  const long n = allocations_in([&] {
    for (int k = 0; k < 20; ++k) {
      a = det.detect(frame.view());
      b = det.detect(noise.view());
      c = det.detect(bad);
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_EQ(a, Status::ok);
  EXPECT_EQ(b, Status::saturated);
  EXPECT_EQ(c, Status::invalid_argument);
  ASSERT_EQ(det.detect(frame.view()), Status::ok);
  for (const Blob& bl : det.blobs()) EXPECT_TRUE(bl.found);
}

TEST(NoAllocationVision, PixelFrontEndPerFrameAfterTheFirst) {
  using namespace parallax;
  using namespace parallax::sim;
  const PinholeCamera<double> cam = PinholeCamera<double>::logitech_c270();
  RenderConfig rc;
  rc.noise = 2;
  PixelFrontEnd fe(cam, square_markers(0.04, 0.005), rc);
  Pose<double> poses[2] = {Pose<double>::Identity(), Pose<double>::Identity()};
  poses[0].translation() = Vec3<double>(0.06, 0, 0.3);
  poses[1].translation() = Vec3<double>(-0.06, 0, 0.3);
  double px[16];
  bool valid[8];
  fe.measure(0, poses, 2, 4, px, valid);  // the first frame may size what it needs
  const long n = allocations_in([&] {
    for (int k = 0; k < 10; ++k) fe.measure(k / 30.0, poses, 2, 4, px, valid);
  });
  EXPECT_EQ(n, 0);
  for (bool v : valid) EXPECT_TRUE(v);
  EXPECT_EQ(fe.stats().images, 22);
  EXPECT_EQ(fe.stats().whole_not_found, 0);
}

// Stereo pairing by capture time: push and pop move frames through fixed rings.
TEST(StereoPairing, PushAndPopAllocateNothing) {
  parallax::vision::StereoPairer<int> p = parallax::vision::StereoPairer<int>::for_frame_rate(30);
  static_assert(noexcept(p.push(parallax::vision::Side::left, 0, 0)));
  parallax::vision::StereoPair<int> out;
  static_assert(noexcept(p.pop(out)));
  long made = 0;
  const long n = ptest_alloc::allocations_in([&] {
    for (int k = 0; k < 1000; ++k) {
      const std::int64_t t = k * 33'333'333LL;
      p.push(parallax::vision::Side::left, t, k);
      if (k % 7 != 3) p.push(parallax::vision::Side::right, t + 5'000'000, k);
      while (p.pop(out)) ++made;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_GT(made, 800);
}

}  // namespace
