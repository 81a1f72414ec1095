// Writers and readers of ROS 2 topics (dds.hpp): ROS 2's QoS profiles and what happens when
// they do not fit, samples with strings and sequences through a reader that reuses its
// buffers, the newest sample kept, and setup errors that name the topic. Each test uses its
// own topics (the program has one domain, ctest's ROS_DOMAIN_ID).
#include <gtest/gtest.h>

#include <cstring>
#include <parallax/ros2/dds.hpp>
#include <string>

#include "ros2/ros2_test_util.hpp"

namespace {

using namespace parallax;
using ros2_test::wait_for;

TEST(Ros2Topics, ProfilesAreRclcppsSensorDataAndDefault) {
  constexpr ros2::Qos s = ros2::Qos::sensor_data();
  EXPECT_EQ(s.reliability, ros2::Qos::Reliability::best_effort);
  EXPECT_EQ(s.durability, ros2::Qos::Durability::volatile_);
  EXPECT_EQ(s.depth, 5);
  constexpr ros2::Qos d = ros2::Qos::default_profile();
  EXPECT_EQ(d.reliability, ros2::Qos::Reliability::reliable);
  EXPECT_EQ(d.durability, ros2::Qos::Durability::volatile_);
  EXPECT_EQ(d.depth, 10);
}

TEST(Ros2Topics, AReliableReaderRefusesABestEffortWriterAndSaysWhichPolicy) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::TwistStamped> w(p, "/topics/qos_mismatch", ros2::Qos::sensor_data());
  ros2::Reader<ros2::msg::TwistStamped> r(p, "/topics/qos_mismatch", ros2::Qos::default_profile());
  ASSERT_TRUE(wait_for([&] { return r.status().incompatible_qos > 0; }));
  EXPECT_EQ(r.status().matched, 0u);
  EXPECT_EQ(ros2::qos_policy_name(r.status().last_policy_id), "reliability");
  EXPECT_GT(w.status().incompatible_qos, 0u);
  EXPECT_EQ(ros2::qos_policy_name(w.status().last_policy_id), "reliability");
  // the other way round is allowed by DDS (a best-effort reader of a reliable writer)
  ros2::Writer<ros2::msg::TwistStamped> w2(p, "/topics/qos_ok", ros2::Qos::default_profile());
  ros2::Reader<ros2::msg::TwistStamped> r2(p, "/topics/qos_ok", ros2::Qos::sensor_data());
  EXPECT_TRUE(wait_for([&] { return r2.status().matched == 1 && w2.status().matched == 1; }));
  EXPECT_EQ(r2.status().incompatible_qos, 0u);
}

TEST(Ros2Topics, JointStatesRoundTripThroughAReusedSample) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::JointState> w(p, "/topics/joint_states");
  ros2::Reader<ros2::msg::JointState> r(p, "/topics/joint_states");
  ASSERT_TRUE(wait_for([&] { return w.status().matched == 1; }));
  EXPECT_FALSE(r.has_sample());
  EXPECT_EQ(r.take_latest(), 0);
  for (int round = 0; round < 3; ++round) {
    // 6 joints, then 2, then 6 again: the reader's buffers shrink and grow
    const int n = round == 1 ? 2 : 6;
    char names[6][32];
    char* name_ptrs[6];
    double q[6];
    for (int i = 0; i < n; ++i) {
      std::snprintf(names[i], sizeof names[i], "j%d_%d", i + 1, round);
      name_ptrs[i] = names[i];
      q[i] = 0.1 * (i + 1) + round;
    }
    ros2::msg::JointState m{};
    m.header.stamp = ros2::to_time(1'000'000'000LL * round + 5);
    char frame[] = "base_link";
    m.header.frame_id = frame;
    m.name = {static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(n), name_ptrs, false};
    m.position = {static_cast<std::uint32_t>(n), static_cast<std::uint32_t>(n), q, false};
    ASSERT_TRUE(w.write(m));
    ASSERT_TRUE(wait_for([&] { return r.take_latest() == 1; }));
    const ros2::msg::JointState& got = r.latest();
    EXPECT_EQ(ros2::to_ns(got.header.stamp), 1'000'000'000LL * round + 5);
    EXPECT_STREQ(got.header.frame_id, "base_link");
    ASSERT_EQ(got.name._length, static_cast<std::uint32_t>(n));
    ASSERT_EQ(got.position._length, static_cast<std::uint32_t>(n));
    EXPECT_EQ(got.velocity._length, 0u);
    for (int i = 0; i < n; ++i) {
      EXPECT_STREQ(got.name._buffer[i], names[i]);
      EXPECT_EQ(got.position._buffer[i], q[i]);
    }
  }
  EXPECT_EQ(r.taken(), 3u);
  EXPECT_EQ(w.failed(), 0u);
}

TEST(Ros2Topics, TakeLatestKeepsTheNewestOfSeveral) {
  ros2::Participant p;
  ros2::Writer<ros2::msg::TwistStamped> w(p, "/topics/newest");
  ros2::Reader<ros2::msg::TwistStamped> r(p, "/topics/newest");
  ASSERT_TRUE(wait_for([&] { return w.status().matched == 1; }));
  char frame[] = "sensor";
  for (int i = 1; i <= 4; ++i) {
    ros2::msg::TwistStamped m{};
    m.header.frame_id = frame;
    m.twist.linear.x = i;
    ASSERT_TRUE(w.write(m));
  }
  int taken = 0;
  ASSERT_TRUE(wait_for([&] {
    taken += r.take_latest();
    return taken == 4;
  }));
  EXPECT_EQ(r.latest().twist.linear.x, 4.0);
  EXPECT_GT(r.source_ns(), 0);
}

TEST(Ros2Topics, SetupErrorsNameTheTopicAndTheRule) {
  ros2::Participant p;
  try {
    ros2::Writer<ros2::msg::TwistStamped> w(p, "parallax/twist");
    ADD_FAILURE() << "a relative name was accepted";
  } catch (const ros2::NameError& e) {
    EXPECT_NE(std::string(e.what()).find("'parallax/twist' must start with '/'"), std::string::npos)
        << e.what();
  }
  try {
    ros2::Qos q = ros2::Qos::default_profile();
    q.depth = 0;
    ros2::Reader<ros2::msg::JointState> r(p, "/topics/depth0", q);
    ADD_FAILURE() << "depth 0 was accepted";
  } catch (const ros2::NameError& e) {
    EXPECT_EQ(std::string(e.what()),
              "rt/topics/depth0 (sensor_msgs/msg/JointState): history depth must be >= 1, got 0");
  }
  EXPECT_THROW(ros2::Participant(233), ros2::NameError);
  EXPECT_THROW(ros2::Participant(-1), ros2::NameError);
}

}  // namespace

namespace {

TEST(Ros2Topics, ATypeMismatchOnATopicIsReportedByTypeName) {
  ros2::Participant a, b;  // as two processes would be
  ros2::Writer<ros2::msg::TwistStamped> w(a, "/topics/wrong_type");
  ros2::Reader<ros2::msg::StereoPixels> r(b, "/topics/wrong_type");
  std::string seen_by_reader, seen_by_writer;
  ASSERT_TRUE(wait_for([&] {
    seen_by_reader = r.mismatch();
    seen_by_writer = w.mismatch();
    return !seen_by_reader.empty() && !seen_by_writer.empty();
  }));
  EXPECT_EQ(r.status().matched, 0u);
  EXPECT_NE(seen_by_reader.find("rt/topics/wrong_type (parallax_msgs/msg/StereoPixels): not "
                                "matched, another type: a writer of "
                                "geometry_msgs::msg::dds_::TwistStamped_ (participant "),
            std::string::npos)
      << seen_by_reader;
  EXPECT_NE(seen_by_reader.find("this side is parallax_msgs::msg::dds_::StereoPixels_"),
            std::string::npos)
      << seen_by_reader;
  EXPECT_NE(seen_by_writer.find("a reader of parallax_msgs::msg::dds_::StereoPixels_"),
            std::string::npos)
      << seen_by_writer;
  // a matched pair reports nothing
  ros2::Writer<ros2::msg::TwistStamped> w2(a, "/topics/right_type");
  ros2::Reader<ros2::msg::TwistStamped> r2(b, "/topics/right_type");
  ASSERT_TRUE(wait_for([&] { return r2.status().matched == 1; }));
  EXPECT_EQ(r2.mismatch(), "");
  EXPECT_EQ(w2.mismatch(), "");
}

TEST(Ros2Topics, AQosRefusalIsReportedByPolicyName) {
  ros2::Participant a, b;
  ros2::Writer<ros2::msg::TwistStamped> w(a, "/topics/qos_words", ros2::Qos::sensor_data());
  ros2::Reader<ros2::msg::TwistStamped> r(b, "/topics/qos_words", ros2::Qos::default_profile());
  ASSERT_TRUE(wait_for([&] { return r.status().incompatible_qos > 0; }));
  EXPECT_EQ(r.mismatch(),
            "rt/topics/qos_words (geometry_msgs/msg/TwistStamped): 1 writer refused for QoS "
            "policy 'reliability'");
}

}  // namespace
