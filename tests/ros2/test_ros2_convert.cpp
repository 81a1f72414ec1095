// Parallax's values as ROS 2 samples and back (convert.hpp): the twist and the stereo pixels
// through DDS as they were set, every malformed StereoPixels refused whole with its problem
// named, and the cyclic calls without an allocation (global operator new counted).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <parallax/ros2/convert.hpp>
#include <parallax/ros2/dds.hpp>
#include <string>

#include "ros2/ros2_test_util.hpp"

namespace {
std::atomic<long> g_news{0};
}

void* operator new(std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++g_news;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
// GCC 12 reports these replacement pairs as mismatched when it inlines them into a caller
// that allocates (a false positive: both sides are malloc/free here).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace parallax;
using ros2_test::wait_for;

io::framed::StereoPixels four_points() {
  io::framed::StereoPixels f;
  f.sequence = 41;
  f.capture_ns = 1'700'000'000'250'000'000ull;
  f.count = 4;
  for (std::size_t i = 0; i < 4; ++i) {
    f.px[i] = {100.0 + i, 200.5 - i, 90.25 + i, 201.0 + 2.0 * i};
    f.left_valid[i] = i != 2;
    f.right_valid[i] = i != 3;
  }
  return f;
}

TEST(Ros2Convert, TheTwistIsLinearThenAngularWithTheCaptureStamp) {
  ros2::TwistStampedSample s("parallax_sensor");
  Twist<double> v;
  v << 0.01, -0.02, 0.03, -0.4, 0.5, -0.6;
  s.set(v, -1);
  EXPECT_STREQ(s.msg().header.frame_id, "parallax_sensor");
  EXPECT_EQ(s.msg().header.stamp.sec, -1);
  EXPECT_EQ(s.msg().header.stamp.nanosec, 999'999'999u);
  EXPECT_EQ(s.msg().twist.linear.y, -0.02);
  EXPECT_EQ(s.msg().twist.angular.x, -0.4);
  EXPECT_EQ(ros2::twist_of(s.msg()), v);
}

TEST(Ros2Convert, StereoPixelsCrossDdsAsTheyWereSet) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::StereoPixels> w(p, "/convert/features");
  ros2::Reader<ros2::msg::StereoPixels> r(p, "/convert/features");
  ASSERT_TRUE(wait_for([&] { return w.status().matched == 1; }));
  ros2::StereoPixelsSample s("left_camera");
  const io::framed::StereoPixels f = four_points();
  s.set(f);
  ASSERT_TRUE(w.write(s.msg()));
  ASSERT_TRUE(wait_for([&] { return r.take_latest() == 1; }));
  io::framed::StereoPixels back;
  back.timestamp_ns = 99;
  const ros2::SampleCheck c = ros2::stereo_pixels_from(r.latest(), back);
  ASSERT_TRUE(c.ok()) << c.what;
  EXPECT_STREQ(r.latest().header.frame_id, "left_camera");
  EXPECT_EQ(back.sequence, 41u);
  EXPECT_EQ(back.capture_ns, f.capture_ns);
  EXPECT_EQ(back.timestamp_ns, 0u);
  ASSERT_EQ(back.count, 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(back.px[i], f.px[i]) << i;
    EXPECT_EQ(back.left_valid[i], f.left_valid[i]) << i;
    EXPECT_EQ(back.right_valid[i], f.right_valid[i]) << i;
  }
}

TEST(Ros2Convert, MalformedStereoPixelsAreRefusedWholeAndNamed) {
  ros2::StereoPixelsSample s("left");
  s.set(four_points());
  const auto refused = [&](ros2::msg::StereoPixels m) {
    io::framed::StereoPixels out;
    out.sequence = 7;
    out.count = 1;
    const ros2::SampleCheck c = ros2::stereo_pixels_from(m, out);
    if (!c.ok()) {
      EXPECT_EQ(out.sequence, 7u);  // untouched
      EXPECT_EQ(out.count, 1u);
    }
    return c.ok() ? std::string("accepted") : std::string(c.what);
  };
  ros2::msg::StereoPixels m = s.msg();
  m.right_valid._length = 3;
  EXPECT_EQ(refused(m), "right_valid and left_valid differ in length");
  m = s.msg();
  m.pixels._length = 15;
  EXPECT_EQ(refused(m), "pixels is not 4 values per point");
  m = s.msg();
  m.left_valid._length = m.right_valid._length = 33;
  m.pixels._length = 4 * 33;
  EXPECT_EQ(refused(m), "more than 32 points");
  m = s.msg();
  m.pixels._buffer = nullptr;
  EXPECT_EQ(refused(m), "a sequence without its buffer");
  m = s.msg();
  m.header.stamp.sec = -5;
  EXPECT_EQ(refused(m), "stamp before the epoch");
  // a NaN in a valid point is refused; in a point invalid in both images it is ignored
  io::framed::StereoPixels f = four_points();
  f.px[1][3] = std::numeric_limits<double>::quiet_NaN();
  s.set(f);
  EXPECT_EQ(refused(s.msg()), "a non-finite pixel of a valid point");
  f.left_valid[1] = f.right_valid[1] = false;
  s.set(f);
  EXPECT_EQ(refused(s.msg()), "accepted");
  f.px[0][0] = std::numeric_limits<double>::infinity();
  s.set(f);
  io::framed::StereoPixels out;
  EXPECT_EQ(ros2::stereo_pixels_from(s.msg(), out).status, Status::non_finite_input);
}

TEST(Ros2Convert, TheCyclicCallsAllocateNothing) {
  ros2::TwistStampedSample t("sensor");
  ros2::StereoPixelsSample s("left");
  const io::framed::StereoPixels f = four_points();
  io::framed::StereoPixels out;
  Twist<double> v = Twist<double>::Constant(0.1);
  const long before = g_news.load();
  for (int i = 0; i < 100; ++i) {
    t.set(v, i);
    s.set(f);
    (void)ros2::stereo_pixels_from(s.msg(), out);
    v += ros2::twist_of(t.msg()) * 1e-3;
  }
  EXPECT_EQ(g_news.load() - before, 0);
  EXPECT_TRUE(std::isfinite(v(0)));
}

}  // namespace
