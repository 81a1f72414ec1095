// The bytes of every ROS 2 message Parallax speaks, as DDS serialises them, against the CDR
// layout of the ROS 2 definition built field by field from the .msg file (cdr.hpp; the .msg
// files of ros2/common_interfaces and ros2/rcl_interfaces, quoted per test), and the DDS type
// names against ROS 2's rule (pkg::msg::dds_::Type_).
#include <gtest/gtest.h>

#include <cstring>
#include <parallax/ros2/dds.hpp>
#include <string>
#include <vector>

#include "ros2/cdr.hpp"
#include "ros2/ros2_test_util.hpp"

namespace {

using namespace parallax;
using ros2_test::wire_bytes;

class Ros2Cdr : public ::testing::Test {
 protected:
  ros2::Participant p;
};

// std_msgs/Header: builtin_interfaces/Time stamp {int32 sec, uint32 nanosec}; string frame_id
void header_cdr(cdr::Out& o, std::int32_t sec, std::uint32_t ns, const std::string& frame) {
  o.i32(sec).u32(ns).string(frame);
}

// Zero padding to a multiple of 4 bytes, whose count the encapsulation options' two low bits
// give (DDS-XTypes 1.3 §7.6.3.1.2), as DDS serialises a sample that ends off a 4-byte boundary.
std::vector<std::uint8_t> padded(std::vector<std::uint8_t> b) {
  const std::size_t pad = (4 - (b.size() % 4)) % 4;
  b.insert(b.end(), pad, 0);
  b[3] = static_cast<std::uint8_t>(pad);
  return b;
}

TEST(Ros2TypeNames, EveryDescriptorHasRos2sDdsTypeName) {
  EXPECT_STREQ(ros2::MessageType<ros2::msg::TwistStamped>::descriptor()->m_typename,
               "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::JointState>::descriptor()->m_typename,
               "sensor_msgs::msg::dds_::JointState_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::CameraInfo>::descriptor()->m_typename,
               "sensor_msgs::msg::dds_::CameraInfo_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::Image>::descriptor()->m_typename,
               "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::Float64MultiArray>::descriptor()->m_typename,
               "std_msgs::msg::dds_::Float64MultiArray_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::JointTrajectory>::descriptor()->m_typename,
               "trajectory_msgs::msg::dds_::JointTrajectory_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::Header>::descriptor()->m_typename,
               "std_msgs::msg::dds_::Header_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::Time>::descriptor()->m_typename,
               "builtin_interfaces::msg::dds_::Time_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::StereoPixels>::descriptor()->m_typename,
               "parallax_msgs::msg::dds_::StereoPixels_");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::ServoStatus>::descriptor()->m_typename,
               "parallax_msgs::msg::dds_::ServoStatus_");
  // and each ROS name maps to its descriptor's name by the rule
  EXPECT_EQ(ros2::dds_type_name(ros2::MessageType<ros2::msg::CameraInfo>::ros_name),
            ros2::MessageType<ros2::msg::CameraInfo>::descriptor()->m_typename);
  EXPECT_EQ(ros2::dds_type_name(ros2::MessageType<ros2::msg::ServoStatus>::ros_name),
            ros2::MessageType<ros2::msg::ServoStatus>::descriptor()->m_typename);
}

// geometry_msgs/TwistStamped: std_msgs/Header header; Twist twist {Vector3 linear, angular},
// Vector3 {float64 x, y, z}.
TEST_F(Ros2Cdr, TwistStamped) {
  ros2::msg::TwistStamped m{};
  m.header.stamp = {1700000000, 123456789};
  char frame[] = "sensor";
  m.header.frame_id = frame;
  m.twist.linear = {0.01, -0.02, 0.03};
  m.twist.angular = {-0.1, 0.2, -0.3};
  cdr::Out o;
  header_cdr(o, 1700000000, 123456789, "sensor");
  o.f64(0.01).f64(-0.02).f64(0.03).f64(-0.1).f64(0.2).f64(-0.3);
  EXPECT_EQ(wire_bytes(p, m, "/cdr/twist"), padded(o.bytes()));
}

// sensor_msgs/JointState: Header header; string[] name; float64[] position, velocity, effort.
TEST_F(Ros2Cdr, JointState) {
  char j1[] = "joint_1", j2[] = "j2";
  char* names[] = {j1, j2};
  double pos[] = {0.5, -1.25}, vel[] = {0.125};
  ros2::msg::JointState m{};
  m.header.stamp = {-3, 7};
  char frame[] = "";
  m.header.frame_id = frame;
  m.name = {2, 2, names, false};
  m.position = {2, 2, pos, false};
  m.velocity = {1, 1, vel, false};
  m.effort = {0, 0, nullptr, false};
  cdr::Out o;
  header_cdr(o, -3, 7, "");
  o.u32(2).string("joint_1").string("j2");
  o.f64_seq({0.5, -1.25}).f64_seq({0.125}).f64_seq({});
  EXPECT_EQ(wire_bytes(p, m, "/cdr/joint_states"), padded(o.bytes()));
}

// sensor_msgs/CameraInfo: Header header; uint32 height, width; string distortion_model;
// float64[] d; float64[9] k; float64[9] r; float64[12] p; uint32 binning_x, binning_y;
// RegionOfInterest roi {uint32 x_offset, y_offset, height, width; bool do_rectify}.
TEST_F(Ros2Cdr, CameraInfo) {
  ros2::msg::CameraInfo m{};
  m.header.stamp = {12, 34};
  char frame[] = "left_optical";
  m.header.frame_id = frame;
  m.height = 480;
  m.width = 640;
  char model[] = "plumb_bob";
  m.distortion_model = model;
  double d[] = {-0.1, 0.01, 0.001, -0.002, 0.0};
  m.d = {5, 5, d, false};
  for (int i = 0; i < 9; ++i) m.k[i] = 100.0 + i;
  for (int i = 0; i < 9; ++i) m.r[i] = i % 4 == 0 ? 1.0 : 0.0;
  for (int i = 0; i < 12; ++i) m.p[i] = 200.0 + i;
  m.binning_x = 1;
  m.binning_y = 2;
  m.roi = {3, 4, 5, 6, true};
  cdr::Out o;
  header_cdr(o, 12, 34, "left_optical");
  o.u32(480).u32(640).string("plumb_bob").f64_seq({-0.1, 0.01, 0.001, -0.002, 0.0});
  for (int i = 0; i < 9; ++i) o.f64(100.0 + i);
  for (int i = 0; i < 9; ++i) o.f64(i % 4 == 0 ? 1.0 : 0.0);
  for (int i = 0; i < 12; ++i) o.f64(200.0 + i);
  o.u32(1).u32(2).u32(3).u32(4).u32(5).u32(6).boolean(true);
  EXPECT_EQ(wire_bytes(p, m, "/cdr/camera_info"), padded(o.bytes()));
}

// sensor_msgs/Image: Header header; uint32 height, width; string encoding; uint8 is_bigendian;
// uint32 step; uint8[] data.
TEST_F(Ros2Cdr, Image) {
  ros2::msg::Image m{};
  m.header.stamp = {5, 6};
  char frame[] = "cam";
  m.header.frame_id = frame;
  m.height = 2;
  m.width = 3;
  char enc[] = "rgb8";
  m.encoding = enc;
  m.is_bigendian = 0;
  m.step = 9;
  std::uint8_t px[18];
  for (int i = 0; i < 18; ++i) px[i] = static_cast<std::uint8_t>(10 * i + 1);
  m.data = {18, 18, px, false};
  cdr::Out o;
  header_cdr(o, 5, 6, "cam");
  o.u32(2).u32(3).string("rgb8").u8(0).u32(9).u32(18);
  for (int i = 0; i < 18; ++i) o.u8(static_cast<std::uint8_t>(10 * i + 1));
  EXPECT_EQ(wire_bytes(p, m, "/cdr/image_raw"), padded(o.bytes()));
}

// std_msgs/Float64MultiArray: MultiArrayLayout layout {MultiArrayDimension[] dim {string
// label; uint32 size, stride}; uint32 data_offset}; float64[] data.
TEST_F(Ros2Cdr, Float64MultiArray) {
  char label[] = "joints";
  ros2::msg::MultiArrayDimension dim{label, 6, 6};
  double q[] = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  ros2::msg::Float64MultiArray m{};
  m.layout.dim = {1, 1, &dim, false};
  m.layout.data_offset = 0;
  m.data = {6, 6, q, false};
  cdr::Out o;
  o.u32(1).string("joints").u32(6).u32(6).u32(0).f64_seq({0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  EXPECT_EQ(wire_bytes(p, m, "/cdr/commands"), padded(o.bytes()));
}

// trajectory_msgs/JointTrajectory: Header header; string[] joint_names;
// JointTrajectoryPoint[] points {float64[] positions, velocities, accelerations, effort;
// builtin_interfaces/Duration time_from_start {int32 sec; uint32 nanosec}}.
TEST_F(Ros2Cdr, JointTrajectory) {
  char a[] = "a";
  char* names[] = {a};
  double pos[] = {1.5};
  ros2::msg::JointTrajectoryPoint pt{};
  pt.positions = {1, 1, pos, false};
  pt.time_from_start = {0, 8000000};
  ros2::msg::JointTrajectory m{};
  m.header.stamp = {1, 2};
  char frame[] = "base";
  m.header.frame_id = frame;
  m.joint_names = {1, 1, names, false};
  m.points = {1, 1, &pt, false};
  cdr::Out o;
  header_cdr(o, 1, 2, "base");
  o.u32(1).string("a").u32(1).f64_seq({1.5}).f64_seq({}).f64_seq({}).f64_seq({});
  o.i32(0).u32(8000000);
  EXPECT_EQ(wire_bytes(p, m, "/cdr/joint_trajectory"), padded(o.bytes()));
}

// parallax_msgs/StereoPixels (ros2/parallax_msgs/msg/StereoPixels.msg): Header header;
// uint32 frame_number; float64[] pixels; bool[] left_valid; bool[] right_valid.
TEST_F(Ros2Cdr, StereoPixels) {
  double px[] = {1, 2, 3, 4, 5, 6, 7, 8};
  bool lv[] = {true, false}, rv[] = {false, true};
  ros2::msg::StereoPixels m{};
  m.header.stamp = {9, 10};
  char frame[] = "left";
  m.header.frame_id = frame;
  m.frame_number = 77;
  m.pixels = {8, 8, px, false};
  m.left_valid = {2, 2, lv, false};
  m.right_valid = {2, 2, rv, false};
  cdr::Out o;
  header_cdr(o, 9, 10, "left");
  o.u32(77).f64_seq({1, 2, 3, 4, 5, 6, 7, 8});
  o.u32(2).boolean(true).boolean(false).u32(2).boolean(false).boolean(true);
  EXPECT_EQ(wire_bytes(p, m, "/cdr/features"), padded(o.bytes()));
}

// parallax_msgs/ServoStatus (ros2/parallax_msgs/msg/ServoStatus.msg): Header header;
// uint8 status; string status_name; bool holding; float64 feature_age, feature_error;
// uint32 points_used, points_total.
TEST_F(Ros2Cdr, ServoStatus) {
  ros2::msg::ServoStatus m{};
  m.header.stamp = {11, 12};
  char frame[] = "sensor";
  m.header.frame_id = frame;
  m.status = 5;
  char name[] = "stale_input";
  m.status_name = name;
  m.holding = true;
  m.feature_age = 0.3;
  m.feature_error = 1.25;
  m.points_used = 3;
  m.points_total = 4;
  cdr::Out o;
  header_cdr(o, 11, 12, "sensor");
  o.u8(5).string("stale_input").boolean(true).f64(0.3).f64(1.25).u32(3).u32(4);
  EXPECT_EQ(wire_bytes(p, m, "/cdr/status"), padded(o.bytes()));
}

}  // namespace
