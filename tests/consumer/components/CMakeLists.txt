cmake_minimum_required(VERSION 3.21)
project(parallax_consumer_components LANGUAGES CXX)
# The optional components, as an installed (or packaged) parallax gives them: the consumer
# names them and links; parallax's config finds yaml-cpp, urdfdom (and the AprilTag library,
# where parallax was built with it, and Cyclone DDS for ros2) for it.
find_package(parallax 0.2 REQUIRED COMPONENTS calib urdf OPTIONAL_COMPONENTS apriltag ros2)
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer_components.cpp)
target_link_libraries(consumer PRIVATE parallax::calib parallax::urdf)
if(parallax_apriltag_FOUND)
  target_link_libraries(consumer PRIVATE parallax::apriltag)
  target_compile_definitions(consumer PRIVATE CONSUMER_APRILTAG=1)
endif()
if(parallax_ros2_FOUND)
  target_link_libraries(consumer PRIVATE parallax::ros2)
  target_compile_definitions(consumer PRIVATE CONSUMER_ROS2=1)
endif()
