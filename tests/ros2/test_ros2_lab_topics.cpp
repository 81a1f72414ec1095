// The lab's topics over DDS (lab_topics.hpp): the feature channel with the UDP link's
// acceptance rule (in sequence, not late; a malformed sample counted and named), ROS time on
// the wire and monotonic time in the process, and joint states by name.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <parallax/io/rt_loop.hpp>
#include <parallax/ros2/lab_topics.hpp>
#include <string>

#include "allocation/new_counter.hpp"
#include "ros2/ros2_test_util.hpp"

namespace {

using namespace parallax;
using ros2_test::wait_for;

io::framed::StereoPixels frame(std::int64_t capture_ns) {
  io::framed::StereoPixels f;
  f.capture_ns = static_cast<std::uint64_t>(capture_ns);
  f.count = 4;
  for (std::size_t i = 0; i < 4; ++i) {
    f.px[i] = {10.0 * i, 20.0 * i, 10.0 * i - 3, 20.0 * i};
    f.left_valid[i] = f.right_valid[i] = true;
  }
  return f;
}

TEST(Ros2LabTopics, FeaturesCrossInSequenceWithRosTimeOnTheWire) {
  ros2::Participant p;
  ros2::FeaturePublisher pub(p, "/lab_topics/features");
  ros2::FeatureSubscriber sub(p, "/lab_topics/features");
  ros2::Reader<ros2::msg::StereoPixels> raw(p, "/lab_topics/features", ros2::Qos::sensor_data());
  ASSERT_TRUE(wait_for([&] { return pub.writer().status().matched == 2; }));
  const std::int64_t capture = io::monotonic_ns();
  ASSERT_TRUE(pub.send(frame(capture)));
  ASSERT_TRUE(wait_for([&] { return sub.poll(io::monotonic_ns()) == 1; }));
  // in the process: monotonic, as the UDP link's (within the two clock offsets' difference)
  EXPECT_NEAR(static_cast<double>(sub.latest().capture_ns), static_cast<double>(capture), 1e5);
  EXPECT_EQ(sub.latest().sequence, 1u);
  EXPECT_EQ(sub.latest().px[3], frame(0).px[3]);
  // on the wire: ROS time (the system clock), within a second of now
  ASSERT_TRUE(wait_for([&] { return raw.take_latest() == 1; }));
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  EXPECT_NEAR(static_cast<double>(raw.latest().header.stamp.sec), static_cast<double>(now.tv_sec),
              1.0);
  EXPECT_STREQ(raw.latest().header.frame_id, "left_camera_optical_frame");
  EXPECT_EQ(raw.latest().frame_number, 1u);
  // the stamp as it came, to the nanosecond, for a command computed from these features
  EXPECT_EQ(sub.latest_stamp_ns(), ros2::to_ns(raw.latest().header.stamp));
}

TEST(Ros2LabTopics, TheGateRefusesLateAndMalformedSamplesAndCountsThem) {
  ros2::Participant p;
  ros2::FeatureSubscriber sub(p, "/lab_topics/gate", 100'000'000);
  ros2::Writer<ros2::msg::StereoPixels> w(p, "/lab_topics/gate", ros2::Qos::sensor_data());
  ASSERT_TRUE(wait_for([&] { return w.status().matched == 1; }));
  ros2::StereoPixelsSample s("left");
  const std::int64_t offset = ros2::system_minus_monotonic_ns();
  const std::int64_t now = io::monotonic_ns();
  const auto send = [&](std::uint32_t seq, std::int64_t capture_mono) {
    io::framed::StereoPixels f = frame(capture_mono + offset);
    f.sequence = seq;
    s.set(f);
    ASSERT_TRUE(w.write(s.msg()));
  };
  send(1, now - 1'000'000);    // fresh
  send(2, now - 500'000'000);  // half a second old: late
  send(1, now - 900'000);      // the same number again: duplicate
  ros2::msg::StereoPixels bad = s.msg();
  bad.pixels._length = 6;  // not 4 per point: malformed
  ASSERT_TRUE(w.write(bad));
  int accepted = 0;
  ASSERT_TRUE(wait_for([&] {
    accepted += sub.poll(now);
    return accepted + sub.rejected(io::Rejection::late) + sub.rejected(io::Rejection::duplicate) +
               sub.rejected(io::Rejection::malformed) ==
           4;
  }));
  EXPECT_EQ(accepted, 1);
  EXPECT_EQ(sub.accepted(), 1);
  EXPECT_EQ(sub.rejected(io::Rejection::late), 1);
  EXPECT_EQ(sub.rejected(io::Rejection::duplicate), 1);
  EXPECT_EQ(sub.rejected(io::Rejection::malformed), 1);
  EXPECT_STREQ(sub.last_check().what, "pixels is not 4 values per point");
  EXPECT_EQ(sub.latest().sequence, 1u);
  EXPECT_LT(sub.age_s(now), 0.01);
}

TEST(Ros2LabTopics, JointStatesAreReadByNameInAnyOrder) {
  const std::array<std::string, 3> names = {"joint_1", "joint_2", "joint_3"};
  char a[] = "joint_3", b[] = "joint_1", c[] = "joint_2", d[] = "gripper";
  char* order[] = {d, a, b, c};
  double pos[] = {0.9, 3.0, 1.0, 2.0};
  ros2::msg::JointState m{};
  m.name = {4, 4, order, false};
  m.position = {4, 4, pos, false};
  Eigen::Vector3d q = Eigen::Vector3d::Constant(-1);
  const long before = ptest_alloc::allocation_count().load();
  const bool taken = ros2::joint_positions_from<3>(m, names, q).ok();
  EXPECT_EQ(ptest_alloc::allocation_count().load() - before, 0);  // the cyclic check
  ASSERT_TRUE(taken);
  EXPECT_EQ(q, Eigen::Vector3d(1.0, 2.0, 3.0));
  const auto refused = [&](const ros2::msg::JointState& bad) {
    Eigen::Vector3d r = Eigen::Vector3d::Constant(-1);
    const ros2::SampleCheck ck = ros2::joint_positions_from<3>(bad, names, r);
    if (!ck.ok()) {
      EXPECT_EQ(r, Eigen::Vector3d::Constant(-1));  // untouched
    }
    return ck.ok() ? std::string("accepted") : std::string(ck.what);
  };
  ros2::msg::JointState bad = m;
  bad.position._length = 3;
  EXPECT_EQ(refused(bad), "position and name differ in length");
  bad = m;
  bad.name._length = bad.position._length = 3;  // joint_2 cut off
  EXPECT_EQ(refused(bad), "a joint name is missing");
  double nan_pos[] = {0.9, 3.0, std::numeric_limits<double>::quiet_NaN(), 2.0};
  bad = m;
  bad.position._buffer = nan_pos;
  EXPECT_EQ(refused(bad), "a non-finite position");
  // a position only an unused joint has may be anything
  double gripper_nan[] = {std::numeric_limits<double>::quiet_NaN(), 3.0, 1.0, 2.0};
  bad = m;
  bad.position._buffer = gripper_nan;
  EXPECT_EQ(refused(bad), "accepted");
}

TEST(Ros2LabTopics, AJointStateSampleCrossesDdsWithItsNames) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::JointState> w(p, "/lab_topics/joint_states");
  ros2::Reader<ros2::msg::JointState> r(p, "/lab_topics/joint_states");
  ASSERT_TRUE(wait_for([&] { return w.status().matched == 1; }));
  const std::array<std::string, 6> names = {"joint_1", "joint_2", "joint_3",
                                            "joint_4", "joint_5", "joint_6"};
  ros2::JointStateSample<6> s(names);
  Eigen::Matrix<double, 6, 1> q;
  q << 0.1, -0.2, 0.3, -0.4, 0.5, -0.6;
  s.set(q, 1'700'000'000'000'000'123);
  ASSERT_TRUE(w.write(s.msg()));
  ASSERT_TRUE(wait_for([&] { return r.take_latest() == 1; }));
  Eigen::Matrix<double, 6, 1> back;
  ASSERT_TRUE((ros2::joint_positions_from<6>(r.latest(), names, back).ok()));
  EXPECT_EQ(back, q);
  EXPECT_EQ(ros2::to_ns(r.latest().header.stamp), 1'700'000'000'000'000'123);
  EXPECT_EQ(r.latest().velocity._length, 0u);
}

}  // namespace
