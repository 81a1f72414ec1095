// A node's entry in the ROS 2 graph (graph.hpp): the ros_discovery_info sample decoded from
// its bytes with the layout of rmw_dds_common's .msg files (Gid: char[N] data; NodeEntitiesInfo:
// string node_namespace, string node_name, Gid[] reader_gid_seq, Gid[] writer_gid_seq;
// ParticipantEntitiesInfo: Gid gid, NodeEntitiesInfo[] node_entities_info_seq), the GIDs
// against the DDS GUIDs of the participant and the endpoints, a late reader served by the
// transient-local writer, and the participant's user data as rmw sets it.
#include <gtest/gtest.h>

#include <cstring>
#include <parallax/ros2/graph.hpp>
#include <string>
#include <vector>

#include "ros2/cdr.hpp"
#include "ros2/ros2_test_util.hpp"

namespace {

using namespace parallax;
using ros2_test::wait_for;

std::vector<std::uint8_t> guid_gid(dds_entity_t e) {
  dds_guid_t g{};
  EXPECT_EQ(dds_get_guid(e, &g), DDS_RETCODE_OK);
  std::vector<std::uint8_t> v(g.v, g.v + 16);
  v.resize(PARALLAX_ROS2_GID_SIZE, 0);  // rmw_cyclonedds: the GUID, then zeros
  return v;
}

TEST(Ros2Graph, TheEntryNamesTheNodeAndItsEndpointsByGuid) {
  ros2::Participant a;
  ros2::Writer<ros2::msg::TwistStamped> twist(a, "/graph/twist");
  ros2::Reader<ros2::msg::JointState> joints(a, "/graph/joint_states");
  ros2::NodeGraphEntry node(a, "parallax_robot", "/lab");
  node.add(twist);
  node.add(joints);
  ASSERT_TRUE(node.publish());

  // another participant joins afterwards and reads the raw bytes
  ros2::Participant b;
  ros2::Reader<ros2::msg::ParticipantEntitiesInfo> r(
      b, "ros_discovery_info", ros2::NodeGraphEntry::graph_qos(), /*raw_topic=*/true);
  EXPECT_EQ(r.topic(), "ros_discovery_info");
  EXPECT_STREQ(ros2::MessageType<ros2::msg::ParticipantEntitiesInfo>::descriptor()->m_typename,
               "rmw_dds_common::msg::dds_::ParticipantEntitiesInfo_");
  std::vector<std::uint8_t> bytes;
  // b's own graph entries (none here) and a's: keep taking until a's arrives
  const std::vector<std::uint8_t> a_gid = guid_gid(a.handle());
  ASSERT_TRUE(wait_for([&] {
    std::vector<std::uint8_t> s = ros2_test::take_bytes(r.handle(), 0.01);
    if (s.size() < 4 + PARALLAX_ROS2_GID_SIZE) return false;
    if (!std::equal(a_gid.begin(), a_gid.end(), s.begin() + 4)) return false;
    bytes = std::move(s);
    return true;
  }));
  cdr::In in(bytes.data(), bytes.size());
  EXPECT_EQ(in.octets(PARALLAX_ROS2_GID_SIZE), a_gid);
  ASSERT_EQ(in.u32(), 1u);  // one node
  EXPECT_EQ(in.string(), "/lab");
  EXPECT_EQ(in.string(), "parallax_robot");
  ASSERT_EQ(in.u32(), 1u);  // readers
  EXPECT_EQ(in.octets(PARALLAX_ROS2_GID_SIZE), guid_gid(joints.handle()));
  ASSERT_EQ(in.u32(), 1u);  // writers
  EXPECT_EQ(in.octets(PARALLAX_ROS2_GID_SIZE), guid_gid(twist.handle()));
  EXPECT_LE(bytes.size() - in.offset(), 3u);  // then only the padding
}

TEST(Ros2Graph, TheParticipantCarriesRmwsEnclaveUserData) {
  ros2::Participant a, b;
  const dds_entity_t builtin =
      dds_create_reader(b.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr);
  ASSERT_GT(builtin, 0);
  dds_guid_t a_guid{};
  ASSERT_EQ(dds_get_guid(a.handle(), &a_guid), DDS_RETCODE_OK);
  std::string user_data;
  ASSERT_TRUE(wait_for([&] {
    void* samples[16] = {};
    dds_sample_info_t infos[16];
    const dds_return_t n = dds_read(builtin, samples, infos, 16, 16);
    for (dds_return_t i = 0; i < n; ++i) {
      const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
      void* ud = nullptr;
      size_t sz = 0;
      if (infos[i].valid_data && std::memcmp(p->key.v, a_guid.v, 16) == 0 &&
          dds_qget_userdata(p->qos, &ud, &sz)) {
        user_data.assign(static_cast<const char*>(ud), sz);
        dds_free(ud);
      }
    }
    if (n > 0) (void)dds_return_loan(builtin, samples, n);
    return !user_data.empty();
  }));
  EXPECT_EQ(user_data, "enclave=/;");
}

TEST(Ros2Graph, BadNodeNamesAreRefused) {
  ros2::Participant a;
  EXPECT_THROW(ros2::NodeGraphEntry(a, "parallax-robot"), ros2::NameError);
  EXPECT_THROW(ros2::NodeGraphEntry(a, ""), ros2::NameError);
  EXPECT_THROW(ros2::NodeGraphEntry(a, "n", "lab"), ros2::NameError);
  EXPECT_NO_THROW(ros2::NodeGraphEntry(a, "parallax_vision", "/"));
}

}  // namespace
