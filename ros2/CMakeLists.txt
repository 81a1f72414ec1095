# The ROS 2 messages on DDS: idlc (Cyclone DDS) compiles the IDL in idl/ to C structs and
# topic descriptors, built here into parallax_ros2, the one compiled part of the component
# parallax::ros2 (the C++ of <parallax/ros2/...> stays header-only). The generated headers are
# installed under include/parallax/ros2/idl_c, which the component adds to the include path.
file(GLOB_RECURSE parallax_ros2_idl CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
idlc_generate(TARGET parallax_ros2_idl_c
              FILES ${parallax_ros2_idl}
              BASE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/idl
              INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/idl
              DEFAULT_EXTENSIBILITY final)
get_target_property(parallax_ros2_generated parallax_ros2_idl_c INTERFACE_SOURCES)
set(parallax_ros2_c ${parallax_ros2_generated})
list(FILTER parallax_ros2_c INCLUDE REGEX "\\.c$")

add_library(parallax_ros2 STATIC ${parallax_ros2_c})
add_library(parallax::ros2 ALIAS parallax_ros2)
add_dependencies(parallax_ros2 parallax_ros2_idl_c_generate)
set_target_properties(parallax_ros2 PROPERTIES EXPORT_NAME ros2 POSITION_INDEPENDENT_CODE ON
                      OUTPUT_NAME parallax_ros2_msgs)
target_include_directories(parallax_ros2 PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/parallax/ros2/idl_c>)
target_link_libraries(parallax_ros2 PUBLIC parallax CycloneDDS::ddsc)
target_compile_definitions(parallax_ros2 INTERFACE PARALLAX_HAVE_ROS2=1)

if(PARALLAX_INSTALL)
  install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/parallax/ros2/idl_c
          FILES_MATCHING PATTERN "*.h" PATTERN "CMakeFiles" EXCLUDE)
  install(DIRECTORY idl/ DESTINATION ${CMAKE_INSTALL_DATADIR}/parallax/ros2/idl)
  install(DIRECTORY parallax_msgs DESTINATION ${CMAKE_INSTALL_DATADIR}/parallax/ros2)
endif()
