// A downstream program on the installed calib and urdf components (and apriltag and ros2,
// where the installation has them): it writes a camera and a two-joint URDF, reads them back
// through parallax, runs the tag detector on a blank image, names a ROS 2 message's DDS type
// from the installed descriptors, and exits 0 when all agree.
#include <cstdio>
#include <fstream>
#include <parallax/calib/files.hpp>
#include <parallax/robot/urdf.hpp>
#ifdef CONSUMER_APRILTAG
#include <parallax/vision/apriltag.hpp>
#endif
#ifdef CONSUMER_ROS2
#include <cstring>
#include <parallax/ros2/dds.hpp>
#endif

int main() {
  const parallax::PinholeCamera<double> cam = parallax::PinholeCamera<double>::logitech_c270();
  parallax::calib::save_camera("consumer_camera.yaml", cam);
  const parallax::PinholeCamera<double> back = parallax::calib::load_camera("consumer_camera.yaml");
  std::ofstream("consumer_arm.urdf") << R"(<?xml version="1.0"?>
<robot name="two">
  <link name="base"/><link name="l1"/><link name="tip"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="tip"/>
    <origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";
  const parallax::robot::UrdfChain arm =
      parallax::robot::load_urdf("consumer_arm.urdf", "base", "tip");
  bool ok = back.fx == cam.fx && arm.joints() == 2;
#ifdef CONSUMER_APRILTAG
  parallax::vision::TagDetector tags;
  const parallax::vision::Image blank(64, 48, parallax::vision::PixelFormat::gray8, 200);
  ok = ok && tags.detect(blank.view()) == parallax::Status::ok && tags.detections().empty();
  std::printf("consumer (apriltag): no tag in a blank image\n");
#endif
#ifdef CONSUMER_ROS2
  const char* type =
      parallax::ros2::MessageType<parallax::ros2::msg::TwistStamped>::descriptor()->m_typename;
  ok = ok && std::strcmp(type, "geometry_msgs::msg::dds_::TwistStamped_") == 0 &&
       parallax::ros2::dds_topic_name("/parallax/twist") == "rt/parallax/twist";
  std::printf("consumer (ros2): %s on rt/parallax/twist\n", type);
#endif
  std::printf("consumer (calib, urdf): camera fx %.5f, %d joints: %s\n", back.fx, arm.joints(),
              ok ? "ok" : "WRONG");
  return ok ? 0 : 1;
}
