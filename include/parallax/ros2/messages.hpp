/// @file
/// The ROS 2 messages Parallax reads and writes, as C structs compiled by Cyclone DDS's `idlc`
/// from the IDL in `ros2/idl/` (written from the `.msg` files; docs/ros2.md). Each has a short
/// name in `parallax::ros2::msg` and a `MessageType` that gives its DDS descriptor and its ROS
/// name.
///
/// The structs are plain C: a `string` is a `char*`, a `sequence<T>` is
/// `{_maximum, _length, _buffer, _release}`. A sample Parallax fills to write points into
/// storage the caller owns (`_release = false`), so writing allocates nothing on Parallax's
/// side; a sample `Reader` takes into is owned by Cyclone's allocator and reused take after take.
#pragma once

#include <builtin_interfaces/msg/Duration.h>
#include <builtin_interfaces/msg/Time.h>
#include <geometry_msgs/msg/TwistStamped.h>
#include <parallax_msgs/msg/ServoStatus.h>
#include <parallax_msgs/msg/StereoPixels.h>
#include <rmw_dds_common/msg/ParticipantEntitiesInfo.h>
#include <sensor_msgs/msg/CameraInfo.h>
#include <sensor_msgs/msg/Image.h>
#include <sensor_msgs/msg/JointState.h>
#include <std_msgs/msg/Float64MultiArray.h>
#include <std_msgs/msg/Header.h>
#include <trajectory_msgs/msg/JointTrajectory.h>

#include "parallax/ros2/names.hpp"

namespace parallax::ros2 {

namespace msg {
using Time = builtin_interfaces_msg_dds__Time_;
using Duration = builtin_interfaces_msg_dds__Duration_;
using Header = std_msgs_msg_dds__Header_;
using Vector3 = geometry_msgs_msg_dds__Vector3_;
using Twist = geometry_msgs_msg_dds__Twist_;
using TwistStamped = geometry_msgs_msg_dds__TwistStamped_;
using JointState = sensor_msgs_msg_dds__JointState_;
using RegionOfInterest = sensor_msgs_msg_dds__RegionOfInterest_;
using CameraInfo = sensor_msgs_msg_dds__CameraInfo_;
using Image = sensor_msgs_msg_dds__Image_;
using MultiArrayDimension = std_msgs_msg_dds__MultiArrayDimension_;
using MultiArrayLayout = std_msgs_msg_dds__MultiArrayLayout_;
using Float64MultiArray = std_msgs_msg_dds__Float64MultiArray_;
using JointTrajectoryPoint = trajectory_msgs_msg_dds__JointTrajectoryPoint_;
using JointTrajectory = trajectory_msgs_msg_dds__JointTrajectory_;
using StereoPixels = parallax_msgs_msg_dds__StereoPixels_;
using ServoStatus = parallax_msgs_msg_dds__ServoStatus_;
using Gid = rmw_dds_common_msg_dds__Gid_;
using NodeEntitiesInfo = rmw_dds_common_msg_dds__NodeEntitiesInfo_;
using ParticipantEntitiesInfo = rmw_dds_common_msg_dds__ParticipantEntitiesInfo_;
}  // namespace msg

/// What DDS needs to know of a message type: `descriptor()` (idlc's topic descriptor) and
/// `ros_name` ("pkg/msg/Type", whose DDS type name is the descriptor's).
template <class M>
struct MessageType;

#define PARALLAX_ROS2_MESSAGE(Alias, CName, RosName)                                     \
  template <>                                                                            \
  struct MessageType<msg::Alias> {                                                       \
    static constexpr const char* ros_name = RosName;                                     \
    static const dds_topic_descriptor_t* descriptor() noexcept { return &CName##_desc; } \
  }
PARALLAX_ROS2_MESSAGE(Time, builtin_interfaces_msg_dds__Time_, "builtin_interfaces/msg/Time");
PARALLAX_ROS2_MESSAGE(Header, std_msgs_msg_dds__Header_, "std_msgs/msg/Header");
PARALLAX_ROS2_MESSAGE(TwistStamped, geometry_msgs_msg_dds__TwistStamped_,
                      "geometry_msgs/msg/TwistStamped");
PARALLAX_ROS2_MESSAGE(JointState, sensor_msgs_msg_dds__JointState_, "sensor_msgs/msg/JointState");
PARALLAX_ROS2_MESSAGE(CameraInfo, sensor_msgs_msg_dds__CameraInfo_, "sensor_msgs/msg/CameraInfo");
PARALLAX_ROS2_MESSAGE(Image, sensor_msgs_msg_dds__Image_, "sensor_msgs/msg/Image");
PARALLAX_ROS2_MESSAGE(Float64MultiArray, std_msgs_msg_dds__Float64MultiArray_,
                      "std_msgs/msg/Float64MultiArray");
PARALLAX_ROS2_MESSAGE(JointTrajectory, trajectory_msgs_msg_dds__JointTrajectory_,
                      "trajectory_msgs/msg/JointTrajectory");
PARALLAX_ROS2_MESSAGE(StereoPixels, parallax_msgs_msg_dds__StereoPixels_,
                      "parallax_msgs/msg/StereoPixels");
PARALLAX_ROS2_MESSAGE(ServoStatus, parallax_msgs_msg_dds__ServoStatus_,
                      "parallax_msgs/msg/ServoStatus");
PARALLAX_ROS2_MESSAGE(ParticipantEntitiesInfo, rmw_dds_common_msg_dds__ParticipantEntitiesInfo_,
                      "rmw_dds_common/msg/ParticipantEntitiesInfo");
#undef PARALLAX_ROS2_MESSAGE

/// `builtin_interfaces/Time` of a nanosecond count (see `stamp_from_ns`).
constexpr msg::Time to_time(std::int64_t ns) noexcept {
  const Stamp s = stamp_from_ns(ns);
  return msg::Time{s.sec, s.nanosec};
}

/// Nanoseconds of a `builtin_interfaces/Time`.
constexpr std::int64_t to_ns(const msg::Time& t) noexcept {
  return ns_from_stamp(Stamp{t.sec, t.nanosec});
}

}  // namespace parallax::ros2
