// ROS 2's naming on DDS (names.hpp): topics, types, the domain id and stamps, against the
// rules of rmw's topic name validation, rmw_cyclonedds's type names and builtin_interfaces/Time.
#include <gtest/gtest.h>

#include <parallax/ros2/names.hpp>
#include <string>

namespace {

using namespace parallax::ros2;

TEST(Ros2Names, TopicsTravelOnRtPlusTheirName) {
  EXPECT_EQ(dds_topic_name("/parallax/twist"), "rt/parallax/twist");
  EXPECT_EQ(dds_topic_name("/joint_states"), "rt/joint_states");
  EXPECT_EQ(dds_topic_name("/left/camera_info"), "rt/left/camera_info");
  EXPECT_EQ(dds_topic_name("/a__b/_hidden"), "rt/a__b/_hidden");  // rmw accepts both
}

TEST(Ros2Names, BadTopicNamesAreRefusedWithTheRule) {
  const auto why = [](const std::string& n) {
    try {
      (void)dds_topic_name(n);
    } catch (const NameError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(why(""), "ROS 2 topic name '' is empty");
  EXPECT_EQ(why("parallax/twist"),
            "ROS 2 topic name 'parallax/twist' must start with '/' (a fully qualified name)");
  EXPECT_EQ(why("/parallax/"), "ROS 2 topic name '/parallax/' must not end with '/'");
  EXPECT_EQ(why("/"), "ROS 2 topic name '/' has no token after '/'");
  EXPECT_EQ(why("/a//b"), "ROS 2 topic name '/a//b' has an empty token ('//')");
  EXPECT_EQ(why("/a/2b"), "ROS 2 topic name '/a/2b' has a token starting with a digit");
  EXPECT_EQ(why("/a-b"),
            "ROS 2 topic name '/a-b' has the character '-' (only A-Z, a-z, 0-9, '_' and '/')");
  EXPECT_EQ(why("/a b"),
            "ROS 2 topic name '/a b' has the character ' ' (only A-Z, a-z, 0-9, '_' and '/')");
  EXPECT_EQ(why("/" + std::string(246, 'a')), "accepted");  // 247 characters
  EXPECT_NE(why("/" + std::string(247, 'a')).find("longer than 247"), std::string::npos);
}

TEST(Ros2Names, TypesAreModuleDdsUnderscoreAndATrailingUnderscore) {
  EXPECT_EQ(dds_type_name("geometry_msgs/msg/TwistStamped"),
            "geometry_msgs::msg::dds_::TwistStamped_");
  EXPECT_EQ(dds_type_name("parallax_msgs/msg/ServoStatus"),
            "parallax_msgs::msg::dds_::ServoStatus_");
  for (const char* bad : {"TwistStamped", "geometry_msgs/TwistStamped", "geometry_msgs/srv/Foo",
                          "/msg/X", "a/msg/", "a/msg/B/c"})
    EXPECT_THROW((void)dds_type_name(bad), NameError) << bad;
}

TEST(Ros2Names, DomainIdFromRosDomainId) {
  EXPECT_EQ(domain_id_from(nullptr), 0);
  EXPECT_EQ(domain_id_from(""), 0);
  EXPECT_EQ(domain_id_from("0"), 0);
  EXPECT_EQ(domain_id_from("42"), 42);
  EXPECT_EQ(domain_id_from("232"), 232);
  for (const char* bad : {"233", "-1", "1x", " 1", "99999999999999999999", "0x10"}) {
    try {
      (void)domain_id_from(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const NameError& e) {
      EXPECT_EQ(std::string(e.what()),
                std::string("ROS_DOMAIN_ID='") + bad + "' is not a domain id in [0, 232]");
    }
  }
}

TEST(Ros2Names, StampsSplitNanosecondsWithNanosecNeverNegative) {
  EXPECT_EQ(stamp_from_ns(0).sec, 0);
  EXPECT_EQ(stamp_from_ns(1'500'000'001).sec, 1);
  EXPECT_EQ(stamp_from_ns(1'500'000'001).nanosec, 500'000'001u);
  EXPECT_EQ(stamp_from_ns(-1).sec, -1);
  EXPECT_EQ(stamp_from_ns(-1).nanosec, 999'999'999u);
  EXPECT_EQ(stamp_from_ns(-1'000'000'000).sec, -1);
  EXPECT_EQ(stamp_from_ns(-1'000'000'000).nanosec, 0u);
  // round trip over a range of values, both signs
  for (std::int64_t ns :
       {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, std::int64_t{1'700'000'000'123'456'789},
        std::int64_t{-987'654'321}, std::int64_t{2'147'483'647'999'999'999}})
    EXPECT_EQ(ns_from_stamp(stamp_from_ns(ns)), ns) << ns;
  // past int32 seconds: saturates, never wraps
  EXPECT_EQ(stamp_from_ns(INT64_MAX).sec, INT32_MAX);
  EXPECT_EQ(stamp_from_ns(INT64_MAX).nanosec, 999'999'999u);
  EXPECT_EQ(stamp_from_ns(INT64_MIN).sec, INT32_MIN);
  EXPECT_EQ(stamp_from_ns(INT64_MIN).nanosec, 0u);
}

}  // namespace
