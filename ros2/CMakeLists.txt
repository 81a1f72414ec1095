# The ROS 2 messages on DDS: idlc (Cyclone DDS) compiles the IDL in idl/ to C structs and
# topic descriptors, built here into parallax_ros2, the one compiled part of the component
# parallax::ros2 (the C++ of <parallax/ros2/...> stays header-only). The generated headers are
# installed under include/parallax/ros2/idl_c, which the component adds to the include path.
#
# The graph entry (ros_discovery_info) is rmw_dds_common's ParticipantEntitiesInfo, whose Gid
# is 24 bytes up to Humble and 16 from Iron: PARALLAX_ROS2_DISTRO says which ROS 2 it is for.
set(PARALLAX_ROS2_DISTRO "jazzy" CACHE STRING
    "The ROS 2 distribution whose ros_discovery_info layout to publish: humble (24-byte Gid) or iron, jazzy, kilted, rolling (16-byte)")
if(PARALLAX_ROS2_DISTRO STREQUAL "humble")
  set(PARALLAX_ROS2_GID_SIZE 24)
elseif(PARALLAX_ROS2_DISTRO MATCHES "^(iron|jazzy|kilted|rolling)$")
  set(PARALLAX_ROS2_GID_SIZE 16)
else()
  message(FATAL_ERROR "PARALLAX_ROS2_DISTRO='${PARALLAX_ROS2_DISTRO}' is not humble, iron, jazzy, kilted or rolling")
endif()
# The IDL as idlc reads it: the source tree's, and Gid.idl made from Gid.idl.in.
set(parallax_ros2_idl_dir ${CMAKE_CURRENT_BINARY_DIR}/idl)
file(GLOB_RECURSE parallax_ros2_idl_src RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/idl CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/idl/*.idl)
set(parallax_ros2_idl "")
foreach(f IN LISTS parallax_ros2_idl_src)
  configure_file(idl/${f} ${parallax_ros2_idl_dir}/${f} COPYONLY)
  list(APPEND parallax_ros2_idl ${parallax_ros2_idl_dir}/${f})
endforeach()
configure_file(idl/rmw_dds_common/msg/Gid.idl.in ${parallax_ros2_idl_dir}/rmw_dds_common/msg/Gid.idl @ONLY)
list(APPEND parallax_ros2_idl ${parallax_ros2_idl_dir}/rmw_dds_common/msg/Gid.idl)
idlc_generate(TARGET parallax_ros2_idl_c
              FILES ${parallax_ros2_idl}
              BASE_DIR ${parallax_ros2_idl_dir}
              INCLUDES ${parallax_ros2_idl_dir}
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
target_compile_definitions(parallax_ros2 INTERFACE PARALLAX_HAVE_ROS2=1
                           PARALLAX_ROS2_GID_SIZE=${PARALLAX_ROS2_GID_SIZE})

if(PARALLAX_INSTALL)
  install(DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/parallax/ros2/idl_c
          FILES_MATCHING PATTERN "*.h" PATTERN "CMakeFiles" EXCLUDE PATTERN "idl" EXCLUDE)
  install(DIRECTORY ${parallax_ros2_idl_dir}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/parallax/ros2/idl)
  install(DIRECTORY parallax_msgs DESTINATION ${CMAKE_INSTALL_DATADIR}/parallax/ros2)
endif()
