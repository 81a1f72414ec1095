/// @file
/// A node's entry in the ROS 2 graph (docs/ros2.md, "In the ROS 2 graph"): what rmw publishes
/// on the topic `ros_discovery_info` for each context so that `ros2 node list`, `ros2 node
/// info` and the graph API name the node of every topic. A sample is
/// `rmw_dds_common/msg/ParticipantEntitiesInfo`: the participant's GID and, per node, its
/// namespace, name and the GIDs of its readers and writers. A GID is the DDS GUID (16 bytes),
/// zero-padded to the distribution's Gid size (24 bytes up to Humble, 16 from Iron: CMake's
/// PARALLAX_ROS2_DISTRO), as rmw_cyclonedds_cpp fills it. QoS as rmw's: reliable, transient
/// local, keep last 1, so a late `ros2` command still reads it.
#pragma once

#include <cstring>
#include <string>
#include <vector>

#include "parallax/ros2/dds.hpp"

namespace parallax::ros2 {

/// The GID rmw gives a DDS entity: its GUID, then zeros.
inline msg::Gid gid_of(dds_entity_t entity) {
  dds_guid_t guid{};
  if (dds_get_guid(entity, &guid) != DDS_RETCODE_OK)
    throw Error("cannot read the GUID of DDS entity " + std::to_string(entity));
  msg::Gid g{};
  static_assert(sizeof g.data >= sizeof guid.v, "a Gid holds a GUID");
  std::memcpy(g.data, guid.v, sizeof guid.v);
  return g;
}

/// One node of this participant in the ROS 2 graph. Add its endpoints, then `publish()`
/// (again after adding more). Setup, not the cyclic path: it allocates.
class NodeGraphEntry {
 public:
  /// `name` as ROS 2 node names are (letters, digits, '_'); `ns` an absolute namespace.
  NodeGraphEntry(Participant& p, std::string name, std::string ns = "/")
      : participant_(p.handle()),
        name_(std::move(name)),
        ns_(std::move(ns)),
        writer_(p, "ros_discovery_info", graph_qos(), /*raw_topic=*/true) {
    if (name_.empty() || name_.size() > 255) throw NameError("ROS 2 node name '" + name_ + "'");
    for (char c : name_)
      if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_'))
        throw NameError("ROS 2 node name '" + name_ + "' has the character '" + c + "'");
    if (ns_.size() > 256) throw NameError("ROS 2 namespace '" + ns_ + "' is longer than 256");
    if (ns_ != "/" && !topic_name_problem(ns_).empty())
      throw NameError("ROS 2 namespace '" + ns_ + "' " + topic_name_problem(ns_));
  }

  template <class M>
  void add(const Writer<M>& w) {
    writers_.push_back(gid_of(w.handle()));
  }
  template <class M>
  void add(const Reader<M>& r) {
    readers_.push_back(gid_of(r.handle()));
  }

  /// Publishes the participant's entry with this node; false if DDS refused it.
  bool publish() {
    msg::NodeEntitiesInfo node{};
    // string<=256: fixed arrays in idlc's C (lengths checked at construction)
    std::memcpy(node.node_namespace, ns_.c_str(), ns_.size() + 1);
    std::memcpy(node.node_name, name_.c_str(), name_.size() + 1);
    node.reader_gid_seq = {static_cast<std::uint32_t>(readers_.size()),
                           static_cast<std::uint32_t>(readers_.size()), readers_.data(), false};
    node.writer_gid_seq = {static_cast<std::uint32_t>(writers_.size()),
                           static_cast<std::uint32_t>(writers_.size()), writers_.data(), false};
    msg::ParticipantEntitiesInfo info{};
    info.gid = gid_of(participant_);
    info.node_entities_info_seq = {1, 1, &node, false};
    return writer_.write(info);
  }
  const Writer<msg::ParticipantEntitiesInfo>& writer() const noexcept { return writer_; }

  /// rmw's QoS for ros_discovery_info.
  static constexpr Qos graph_qos() noexcept {
    return {Qos::Reliability::reliable, Qos::Durability::transient_local, 1};
  }

 private:
  dds_entity_t participant_;
  std::string name_, ns_;
  Writer<msg::ParticipantEntitiesInfo> writer_;
  std::vector<msg::Gid> readers_, writers_;
};

}  // namespace parallax::ros2
