cmake_minimum_required(VERSION 3.21)
project(parallax_consumer_components LANGUAGES CXX)
# The optional components, as an installed (or packaged) parallax gives them: the consumer
# names them and links; parallax's config finds yaml-cpp and urdfdom for it.
find_package(parallax 0.2 REQUIRED COMPONENTS calib urdf)
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/consumer_components.cpp)
target_link_libraries(consumer PRIVATE parallax::calib parallax::urdf)
