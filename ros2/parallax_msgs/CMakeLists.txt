# A ROS 2 package (colcon build) of Parallax's own messages. Parallax itself does not build
# this file: it compiles the DDS form of the same messages (../idl/parallax_msgs) with idlc.
cmake_minimum_required(VERSION 3.8)
project(parallax_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/StereoPixels.msg"
  "msg/ServoStatus.msg"
  DEPENDENCIES std_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
