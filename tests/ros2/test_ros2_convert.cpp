// Parallax's values as ROS 2 samples and back (convert.hpp): the twist and the stereo pixels
// through DDS as they were set, every malformed StereoPixels refused whole with its problem
// named, and the cyclic calls without an allocation (allocation/new_counter.cpp).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <new>
#include <parallax/ros2/convert.hpp>
#include <parallax/ros2/dds.hpp>
#include <string>
#include <vector>

#include "allocation/new_counter.hpp"
#include "ros2/ros2_test_util.hpp"

namespace {

using namespace parallax;
using ros2_test::wait_for;

PinholeCamera<double> camera_of(double fx, double fy, double cx, double cy, int width, int height) {
  PinholeCamera<double> c;
  c.fx = fx;
  c.fy = fy;
  c.cx = cx;
  c.cy = cy;
  c.width = width;
  c.height = height;
  return c;
}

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
  std::vector<std::uint8_t> px(4 * 3 * 3, 9);
  ros2::ImageSample img(4, 3, vision::PixelFormat::rgb8, "left");
  ros2::CameraInfoSample info(camera_of(500, 500, 2, 1.5, 4, 3), "left");
  const long before = ptest_alloc::allocation_count().load();
  for (int i = 0; i < 100; ++i) {
    t.set(v, i);
    s.set(f);
    EXPECT_TRUE(img.set(vision::ImageView::packed(px.data(), 4, 3, vision::PixelFormat::rgb8), i));
    info.set_stamp(i);
    (void)ros2::stereo_pixels_from(s.msg(), out);
    v += ros2::twist_of(t.msg()) * 1e-3;
  }
  EXPECT_EQ(ptest_alloc::allocation_count().load() - before, 0);
  EXPECT_TRUE(std::isfinite(v(0)));
}

}  // namespace

namespace {

TEST(Ros2Convert, AnImageIsViewedInPlaceOrRefusedWhole) {
  std::vector<std::uint8_t> px(4 * 3 * 3 + 8, 7);  // 4 × 3 rgb8, rows of 12 bytes padded to 14
  char enc[] = "rgb8";
  ros2::msg::Image m{};
  m.width = 4;
  m.height = 3;
  m.step = 14;
  m.encoding = enc;
  m.data = {static_cast<std::uint32_t>(px.size()), static_cast<std::uint32_t>(px.size()), px.data(),
            false};
  px.resize(14 * 3);
  m.data._length = 14 * 3;
  m.data._buffer = px.data();
  vision::ImageView v;
  ASSERT_TRUE(ros2::image_view_of(m, v).ok());
  EXPECT_EQ(v.data, px.data());  // no copy
  EXPECT_EQ(v.width, 4);
  EXPECT_EQ(v.height, 3);
  EXPECT_EQ(v.stride, 14);
  EXPECT_EQ(v.format, vision::PixelFormat::rgb8);
  EXPECT_EQ(v.check(), Status::ok);
  char mono[] = "mono8", bgr[] = "bgr8";
  m.encoding = mono;
  ASSERT_TRUE(ros2::image_view_of(m, v).ok());
  EXPECT_EQ(v.format, vision::PixelFormat::gray8);
  m.encoding = bgr;
  ASSERT_TRUE(ros2::image_view_of(m, v).ok());
  EXPECT_EQ(v.format, vision::PixelFormat::bgr8);
  const auto refused = [&](ros2::msg::Image bad) {
    vision::ImageView out;
    out.width = -5;
    const ros2::SampleCheck c = ros2::image_view_of(bad, out);
    if (!c.ok()) {
      EXPECT_EQ(out.width, -5);  // untouched
    }
    return c.ok() ? std::string("accepted") : std::string(c.what);
  };
  ros2::msg::Image bad = m;
  char rgba[] = "rgba8";
  bad.encoding = rgba;
  EXPECT_EQ(refused(bad), "an encoding other than rgb8, bgr8 or mono8");
  bad = m;
  bad.encoding = enc;
  bad.step = 11;
  EXPECT_EQ(refused(bad), "a step shorter than a row");
  bad = m;
  bad.encoding = enc;
  bad.data._length = 14 * 3 - 1;
  EXPECT_EQ(refused(bad), "fewer data bytes than step times height");
  bad = m;
  bad.width = 0;
  EXPECT_EQ(refused(bad), "a width or height of 0 or above 32768");
  bad = m;
  bad.encoding = nullptr;
  EXPECT_EQ(refused(bad), "no encoding");
  bad = m;
  bad.encoding = enc;
  bad.height = 70000;
  EXPECT_EQ(refused(bad), "a width or height of 0 or above 32768");
}

ros2::msg::CameraInfo c270_info(char* model, double* d, std::uint32_t n) {
  ros2::msg::CameraInfo m{};
  m.width = 640;
  m.height = 480;
  m.distortion_model = model;
  m.d = {n, n, d, false};
  const double k[9] = {810.5, 0, 319.2, 0, 811.25, 241.7, 0, 0, 1};
  for (int i = 0; i < 9; ++i) m.k[i] = k[i];
  return m;
}

TEST(Ros2Convert, CameraInfoGivesTheCameraOfItsKAndD) {
  char plumb[] = "plumb_bob";
  double d5[] = {-0.1, 0.02, 0.001, -0.002, 0.003};
  PinholeCamera<double> cam;
  ASSERT_TRUE(ros2::camera_from(c270_info(plumb, d5, 5), cam).ok());
  PinholeCamera<double> ref = camera_of(810.5, 811.25, 319.2, 241.7, 640, 480);
  ref.distortion = BrownConrady<double>::from_opencv(d5, 5);
  ref.validate();
  for (const Vec2<double>& xy : {Vec2<double>(0.1, -0.2), Vec2<double>(-0.3, 0.25)}) {
    EXPECT_EQ(cam.to_pixel(xy), ref.to_pixel(xy));
  }
  EXPECT_EQ(cam.distortion->k1, -0.1);
  EXPECT_EQ(cam.distortion->p2, -0.002);
  EXPECT_EQ(cam.distortion->k3, 0.003);
  char fish[] = "equidistant", none[] = "";
  double d4[] = {0.1, -0.01, 0.001, -0.0001};
  ASSERT_TRUE(ros2::camera_from(c270_info(fish, d4, 4), cam).ok());
  ASSERT_TRUE(cam.fisheye.has_value());
  EXPECT_FALSE(cam.distortion.has_value());
  EXPECT_EQ(cam.fisheye->k4, -0.0001);
  ASSERT_TRUE(ros2::camera_from(c270_info(none, nullptr, 0), cam).ok());
  EXPECT_FALSE(cam.distortion.has_value() || cam.fisheye.has_value());
}

// A camera as a driver would publish its camera_info, through DDS, read back by camera_from:
// the same camera (K, size, D under each model), and the fields camera_calibration sets.
TEST(Ros2Convert, ACameraInfoSampleCrossesDdsAndReadsBackAsItsCamera) {
  const PinholeCamera<double> c = camera_of(812.25, 809.5, 318.75, 244.125, 640, 480);
  const double d8[] = {-0.2, 0.05, 0.001, -0.002, 0.01, 0.003, -0.004, 0.0005};
  PinholeCamera<double> plain = c, rational = c, fish = c;
  rational.distortion = BrownConrady<double>::from_opencv(d8, 8);
  fish.fisheye = Equidistant<double>{0.1, -0.02, 0.003, -0.0004};
  ros2::Participant p;
  ros2::Writer<ros2::msg::CameraInfo> w(p, "/convert/camera_info");
  ros2::Reader<ros2::msg::CameraInfo> r(p, "/convert/camera_info");
  ASSERT_TRUE(wait_for([&] { return w.status().matched == 1; }));
  const char* models[] = {"plumb_bob", "rational_polynomial", "equidistant"};
  const std::uint32_t lengths[] = {5, 8, 4};
  int k = 0;
  for (const PinholeCamera<double>* cam : {&plain, &rational, &fish}) {
    ros2::CameraInfoSample s(*cam, "left_camera");
    s.set_stamp(1'700'000'000'500'000'000);
    ASSERT_TRUE(w.write(s.msg()));
    ASSERT_TRUE(wait_for([&] { return r.take_latest() == 1; }));
    const ros2::msg::CameraInfo& m = r.latest();
    EXPECT_STREQ(m.distortion_model, models[k]);
    EXPECT_EQ(m.d._length, lengths[k]);
    EXPECT_STREQ(m.header.frame_id, "left_camera");
    EXPECT_EQ(m.header.stamp.sec, 1'700'000'000);
    EXPECT_EQ(m.header.stamp.nanosec, 500'000'000u);
    EXPECT_EQ(m.k[2], 318.75);
    EXPECT_EQ(m.k[5], 244.125);
    EXPECT_EQ(m.r[0] + m.r[4] + m.r[8], 3.0);  // R = I: no rectification
    EXPECT_EQ(m.p[0], 812.25);
    EXPECT_EQ(m.p[3], 0.0);  // no baseline term: the camera on its own
    EXPECT_EQ(m.p[10], 1.0);
    PinholeCamera<double> back;
    ASSERT_TRUE(ros2::camera_from(m, back).ok()) << models[k];
    EXPECT_EQ(back.width, 640);
    EXPECT_EQ(back.height, 480);
    for (const Vec2<double>& xy : {Vec2<double>(0.1, -0.2), Vec2<double>(-0.3, 0.25)})
      EXPECT_EQ(back.to_pixel(xy), cam->to_pixel(xy)) << models[k];
    ++k;
  }
  PinholeCamera<double> tilted = c;
  const double d14[] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0};
  tilted.distortion = BrownConrady<double>::from_opencv(d14, 14);
  EXPECT_THROW(ros2::CameraInfoSample(tilted, "x"), std::invalid_argument);
}

// An image as a driver would publish it: packed rows whatever the view's stride, through
// DDS, viewed in place by image_view_of with every byte as set.
TEST(Ros2Convert, AnImageSamplePacksItsRowsAndCrossesDds) {
  const int w = 7, h = 5;
  std::vector<std::uint8_t> strided(static_cast<std::size_t>(h) * 32, 0xEE);
  for (int v = 0; v < h; ++v)
    for (int i = 0; i < 3 * w; ++i)
      strided[static_cast<std::size_t>(32 * v + i)] = static_cast<std::uint8_t>(10 * v + i);
  const vision::ImageView view{strided.data(), w, h, 32, vision::PixelFormat::bgr8};
  ros2::ImageSample s(w, h, vision::PixelFormat::bgr8, "right_camera");
  ASSERT_TRUE(s.set(view, 1'700'000'001'000'000'007));
  EXPECT_FALSE(s.set(vision::ImageView{strided.data(), w, h, 32, vision::PixelFormat::rgb8}, 0));
  EXPECT_FALSE(
      s.set(vision::ImageView{strided.data(), w - 1, h, 32, vision::PixelFormat::bgr8}, 0));
  ros2::Participant p;
  ros2::Writer<ros2::msg::Image> wr(p, "/convert/image");
  ros2::Reader<ros2::msg::Image> rd(p, "/convert/image");
  ASSERT_TRUE(wait_for([&] { return wr.status().matched == 1; }));
  ASSERT_TRUE(wr.write(s.msg()));
  ASSERT_TRUE(wait_for([&] { return rd.take_latest() == 1; }));
  const ros2::msg::Image& m = rd.latest();
  EXPECT_STREQ(m.encoding, "bgr8");
  EXPECT_EQ(m.step, 3u * w);
  EXPECT_EQ(m.header.stamp.nanosec, 7u);
  vision::ImageView back;
  ASSERT_TRUE(ros2::image_view_of(m, back).ok());
  EXPECT_EQ(back.format, vision::PixelFormat::bgr8);
  for (int v = 0; v < h; ++v)
    for (int i = 0; i < 3 * w; ++i)
      ASSERT_EQ(back.data[back.stride * v + i], 10 * v + i) << "row " << v << " byte " << i;
  EXPECT_THROW(ros2::ImageSample(0, 4, vision::PixelFormat::rgb8, "x"), std::invalid_argument);
}

TEST(Ros2Convert, ACameraInfoThatDoesNotFitIsRefusedWhole) {
  char plumb[] = "plumb_bob", rational[] = "rational_polynomial", other[] = "fov";
  double d5[] = {-0.1, 0.02, 0.001, -0.002, 0.003};
  const auto refused = [](const ros2::msg::CameraInfo& m) {
    PinholeCamera<double> out;
    out.fx = 123;
    const ros2::SampleCheck c = ros2::camera_from(m, out);
    if (!c.ok()) {
      EXPECT_EQ(out.fx, 123);  // untouched
    }
    return c.ok() ? std::string("accepted") : std::string(c.what);
  };
  EXPECT_EQ(refused(c270_info(plumb, d5, 4)), "plumb_bob with a D of other than 5");
  EXPECT_EQ(refused(c270_info(rational, d5, 5)), "rational_polynomial with a D of other than 8");
  EXPECT_EQ(refused(c270_info(other, d5, 5)),
            "a distortion_model other than plumb_bob, rational_polynomial or equidistant");
  ros2::msg::CameraInfo m = c270_info(plumb, d5, 5);
  m.k[1] = 0.5;
  EXPECT_EQ(refused(m), "a skew (K[1]) other than 0");
  m = c270_info(plumb, d5, 5);
  m.k[4] = 0;
  EXPECT_EQ(refused(m), "fx or fy not > 0");
  m = c270_info(plumb, d5, 5);
  m.k[2] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(refused(m), "a non-finite K");
  m = c270_info(plumb, d5, 5);
  m.k[8] = 2;
  EXPECT_EQ(refused(m), "K's last row not [0 0 1] or K[3] not 0");
  m = c270_info(plumb, d5, 5);
  m.binning_x = 2;
  EXPECT_EQ(refused(m), "binning");
  m = c270_info(plumb, d5, 5);
  m.roi = {10, 10, 100, 100, false};
  EXPECT_EQ(refused(m), "a region of interest other than the full image");
  m = c270_info(plumb, d5, 5);
  m.roi = {0, 0, 480, 640, false};  // the full image (x_offset, y_offset, height, width)
  EXPECT_EQ(refused(m), "accepted");
  double d_nan[] = {-0.1, std::numeric_limits<double>::quiet_NaN(), 0, 0, 0};
  EXPECT_EQ(refused(c270_info(plumb, d_nan, 5)), "a non-finite D");
  m = c270_info(plumb, d5, 5);
  m.height = 0;
  EXPECT_EQ(refused(m), "a width or height of 0 or above 32768");
}

TEST(Ros2Convert, JointCommandsAreDataAloneForForwardCommandController) {
  ros2::JointCommandSample<6> s;
  Eigen::Matrix<double, 6, 1> q;
  q << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  const long before = ptest_alloc::allocation_count().load();
  s.set(q);
  EXPECT_EQ(ptest_alloc::allocation_count().load() - before, 0);
  ASSERT_EQ(s.msg().data._length, 6u);
  EXPECT_EQ(s.msg().data._buffer[5], 0.6);
  EXPECT_EQ(s.msg().layout.dim._length, 0u);
  EXPECT_EQ(s.msg().layout.data_offset, 0u);
}

}  // namespace
