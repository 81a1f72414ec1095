cmake_minimum_required(VERSION 3.21)
# The version has one source, include/parallax/version.hpp; project() takes it from there.
file(STRINGS ${CMAKE_CURRENT_LIST_DIR}/include/parallax/version.hpp parallax_version_lines
     REGEX "^#define PARALLAX_VERSION_(MAJOR|MINOR|PATCH) ")
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "PARALLAX_VERSION_${part} ([0-9]+)" _ "${parallax_version_lines}")
  set(parallax_version_${part} ${CMAKE_MATCH_1})
endforeach()
project(parallax
        VERSION ${parallax_version_MAJOR}.${parallax_version_MINOR}.${parallax_version_PATCH}
        LANGUAGES CXX
        DESCRIPTION "Header-only stereo image-based visual servoing on Eigen")

option(PARALLAX_BUILD_TESTS "Build the Parallax test suite" ${PROJECT_IS_TOP_LEVEL})
option(PARALLAX_BUILD_EXAMPLES "Build the Parallax teaching examples (examples/)" ${PROJECT_IS_TOP_LEVEL})
option(PARALLAX_BUILD_APPS "Build the Parallax programs (apps/: parallax_demo, parallax_stream, …)" ${PROJECT_IS_TOP_LEVEL})
option(PARALLAX_BUILD_BENCHMARKS "Build the Parallax Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(PARALLAX_INSTALL "Generate Parallax's install and export rules" ${PROJECT_IS_TOP_LEVEL})
option(PARALLAX_BUILD_FUZZERS "Build the libFuzzer targets of the decoders (clang only)" OFF)
option(PARALLAX_SANITIZE "Build tests, examples and benchmarks with ASan + UBSan" OFF)
option(PARALLAX_BUILD_PYTHON "Build the parallax Python module where pybind11 is found" ${PROJECT_IS_TOP_LEVEL})
if(PARALLAX_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Eigen: reuse a parent project's target; otherwise find it. The request is unversioned on
# purpose (a versioned request rejects Eigen 5's config); the 3.4 floor is checked by hand.
if(NOT TARGET Eigen3::Eigen)
  find_package(Eigen3 REQUIRED NO_MODULE)
  if(DEFINED Eigen3_VERSION AND Eigen3_VERSION VERSION_LESS 3.4)
    message(FATAL_ERROR "parallax needs Eigen >= 3.4, found ${Eigen3_VERSION}")
  endif()
endif()

include(GNUInstallDirs)  # before the target: INSTALL_INTERFACE reads CMAKE_INSTALL_INCLUDEDIR
add_library(parallax INTERFACE)
add_library(parallax::parallax ALIAS parallax)
target_include_directories(parallax INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(parallax INTERFACE Eigen3::Eigen)
target_compile_features(parallax INTERFACE cxx_std_17)

# Optional component: OpenCV (Debian: libopencv-dev) for PNG/JPEG files and the
# zero-copy cv::Mat view, <parallax/vision/opencv.hpp>. The core, its tests and the demo build
# without it. Installed as the component `opencv`: find_package(parallax COMPONENTS opencv).
find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs videoio)
if(OpenCV_FOUND)
  add_library(parallax_opencv INTERFACE)
  add_library(parallax::opencv ALIAS parallax_opencv)
  set_target_properties(parallax_opencv PROPERTIES EXPORT_NAME opencv)
  target_link_libraries(parallax_opencv INTERFACE parallax ${OpenCV_LIBS})
  # OpenCV's imported targets carry their include directories where it is installed.
  target_include_directories(parallax_opencv SYSTEM INTERFACE $<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>)
  target_compile_definitions(parallax_opencv INTERFACE PARALLAX_HAVE_OPENCV=1)
  message(STATUS "parallax: OpenCV ${OpenCV_VERSION} found: parallax::opencv (PNG/JPEG files, cv::Mat views, cameras and video)")
else()
  message(STATUS "parallax: OpenCV not found (Debian: libopencv-dev): no PNG/JPEG files or cv::Mat views")
endif()

# Optional component: calibration files, <parallax/calib/files.hpp>, on yaml-cpp
# (Debian: libyaml-cpp-dev; docs/calibration.md says why yaml-cpp). Installed as the
# component `calib`.
find_package(yaml-cpp QUIET)
if(TARGET yaml-cpp)
  add_library(parallax_calib INTERFACE)
  add_library(parallax::calib ALIAS parallax_calib)
  set_target_properties(parallax_calib PROPERTIES EXPORT_NAME calib)
  target_link_libraries(parallax_calib INTERFACE parallax yaml-cpp)
  message(STATUS "parallax: yaml-cpp ${yaml-cpp_VERSION} found: parallax::calib (ROS / OpenCV calibration files)")
else()
  message(STATUS "parallax: yaml-cpp not found (Debian: libyaml-cpp-dev): no calibration files (parallax::calib)")
endif()

# Optional component: robots from URDF, <parallax/robot/urdf.hpp>, on urdfdom
# (Debian: liburdfdom-dev). Installed as the component `urdf`.
find_package(urdfdom QUIET)
if(TARGET urdfdom::urdfdom_model)
  add_library(parallax_urdf INTERFACE)
  add_library(parallax::urdf ALIAS parallax_urdf)
  set_target_properties(parallax_urdf PROPERTIES EXPORT_NAME urdf)
  target_link_libraries(parallax_urdf INTERFACE parallax urdfdom::urdfdom_model)
  message(STATUS "parallax: urdfdom found: parallax::urdf (robots from URDF)")
else()
  message(STATUS "parallax: urdfdom not found (Debian: liburdfdom-dev): no robots from URDF (parallax::urdf)")
endif()

# Optional component: AprilTag targets, <parallax/vision/apriltag.hpp>, on the AprilTag
# library (Debian: libapriltag-dev). Installed as the component `apriltag`.
find_package(apriltag QUIET CONFIG)
if(TARGET apriltag::apriltag)
  add_library(parallax_apriltag INTERFACE)
  add_library(parallax::apriltag ALIAS parallax_apriltag)
  set_target_properties(parallax_apriltag PROPERTIES EXPORT_NAME apriltag)
  target_link_libraries(parallax_apriltag INTERFACE parallax apriltag::apriltag)
  target_compile_definitions(parallax_apriltag INTERFACE PARALLAX_HAVE_APRILTAG=1)
  message(STATUS "parallax: AprilTag ${apriltag_VERSION} found: parallax::apriltag (AprilTag targets)")
else()
  message(STATUS "parallax: AprilTag not found (Debian: libapriltag-dev): no AprilTag targets (parallax::apriltag)")
endif()

# Optional component: ROS 2 topics over DDS, <parallax/ros2/...>, on Eclipse Cyclone DDS
# (Debian: cyclonedds-dev, and cyclonedds-tools for idlc). Installed as the component `ros2`;
# the one component with a compiled part (the C that idlc generates from ros2/idl).
find_package(CycloneDDS QUIET CONFIG)
find_program(PARALLAX_IDLC idlc)
if(TARGET CycloneDDS::ddsc AND PARALLAX_IDLC)
  enable_language(C)
  add_subdirectory(ros2)
  message(STATUS "parallax: Cyclone DDS ${CycloneDDS_VERSION} found: parallax::ros2 (ROS 2 topics over DDS)")
else()
  message(STATUS "parallax: Cyclone DDS or idlc not found (Debian: cyclonedds-dev cyclonedds-tools): no ROS 2 topics (parallax::ros2)")
endif()

# Warnings for the project's own targets (never imposed on consumers).
add_library(parallax_warnings INTERFACE)
target_compile_options(parallax_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-Wall -Wextra -Wpedantic -Werror>
  # GoogleTest's TYPED_TEST_SUITE(Name, Types) leaves its variadic argument empty.
  $<$<CXX_COMPILER_ID:Clang,AppleClang>:-Wno-gnu-zero-variadic-macro-arguments>)

# The thesis application (apps/thesis/, apps/catch/), shared by the programs, tests,
# benchmarks and the Python module's catch runs; the sanitizer pass's tests do not use it
# (tests/CMakeLists.txt).
if(PARALLAX_BUILD_APPS OR PARALLAX_BUILD_BENCHMARKS OR (PARALLAX_BUILD_TESTS AND NOT PARALLAX_SANITIZE))
  set(PARALLAX_BUILD_THESIS ON)
else()
  set(PARALLAX_BUILD_THESIS OFF)
endif()

# The Python module (python/; not in the sanitizer pass, whose runtime a Python process lacks).
# Before the install rules: the .deb depends on python3-numpy when it carries the module.
if(PARALLAX_BUILD_PYTHON AND NOT PARALLAX_SANITIZE)
  add_subdirectory(python)
endif()

if(PARALLAX_INSTALL)
  include(CMakePackageConfigHelpers)
  install(TARGETS parallax EXPORT parallaxTargets)
  install(DIRECTORY include/parallax DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(PARALLAX_CMAKE_DIR ${CMAKE_INSTALL_DATADIR}/cmake/parallax)
  install(EXPORT parallaxTargets NAMESPACE parallax:: DESTINATION ${PARALLAX_CMAKE_DIR})
  # The optional components, each its own export set: parallaxConfig.cmake finds a component's
  # dependency for the consumer before it includes the component's targets.
  foreach(component opencv calib urdf apriltag ros2)
    if(TARGET parallax_${component})
      install(TARGETS parallax_${component} EXPORT parallax_${component}Targets)
      install(EXPORT parallax_${component}Targets NAMESPACE parallax::
              DESTINATION ${PARALLAX_CMAKE_DIR})
    endif()
  endforeach()
  configure_package_config_file(cmake/parallaxConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/parallaxConfig.cmake
    INSTALL_DESTINATION ${PARALLAX_CMAKE_DIR})
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/parallaxConfigVersion.cmake
    COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/parallaxConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/parallaxConfigVersion.cmake
          DESTINATION ${PARALLAX_CMAKE_DIR})
  install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/parallax)
  # pkg-config (arch-independent: header-only), relocatable: the prefix is found from the
  # .pc file's own place, so `cmake --install --prefix P` works for any P.
  set(PARALLAX_PC_DIR ${CMAKE_INSTALL_DATADIR}/pkgconfig)
  file(RELATIVE_PATH parallax_pc_up /${PARALLAX_PC_DIR} /)
  set(PARALLAX_PC_PREFIX "\${pcfiledir}/${parallax_pc_up}")
  string(REGEX REPLACE "/$" "" PARALLAX_PC_PREFIX "${PARALLAX_PC_PREFIX}")
  configure_file(cmake/parallax.pc.in ${CMAKE_CURRENT_BINARY_DIR}/parallax.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/parallax.pc DESTINATION ${PARALLAX_PC_DIR})

  # `cpack -G DEB` in the build directory: one package, parallax, with the headers, the CMake
  # package (and its components) and the programs in /usr/bin. Depends: what the headers and
  # the installed components need to build a consumer (Eigen, yaml-cpp, urdfdom), and the
  # shared libraries the programs link, found by dpkg-shlibdeps. OpenCV's headers are a
  # Recommends: the opencv component wants them, the rest does not.
  set(CPACK_PACKAGE_NAME parallax)
  set(CPACK_PACKAGE_VENDOR "The Parallax developers")
  set(CPACK_PACKAGE_CONTACT "The Parallax developers <parallax@localhost>")
  set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
  set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
  set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
  set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
  set(CPACK_DEBIAN_PACKAGE_SECTION science)
  set(CPACK_DEBIAN_PACKAGE_DEPENDS "libeigen3-dev (>= 3.4)")
  if(TARGET parallax_calib)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libyaml-cpp-dev")
  endif()
  if(TARGET parallax_urdf)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", liburdfdom-dev")
  endif()
  if(TARGET parallax_apriltag)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", libapriltag-dev")
  endif()
  if(TARGET parallax_ros2)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", cyclonedds-dev")
  endif()
  if(TARGET parallax_python)
    string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3, python3-numpy")
  endif()
  if(TARGET parallax_opencv)
    set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "libopencv-dev")
  endif()
  find_program(PARALLAX_DPKG_SHLIBDEPS dpkg-shlibdeps)
  if(PARALLAX_DPKG_SHLIBDEPS)
    set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
  endif()
  set(CPACK_GENERATOR DEB)
  include(CPack)
endif()

# Before any add_test: the examples' and benchmarks' smoke tests register only once testing is on.
if(PARALLAX_BUILD_TESTS OR PARALLAX_BUILD_BENCHMARKS)
  enable_testing()
endif()
# The tools the tests compare with (python3-opencv, python3-pil, ...) run on Debian's python3
# first: another one earlier on PATH may lack them.
if(PARALLAX_BUILD_TESTS)
  find_program(PARALLAX_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(NOT PARALLAX_PYTHON3)
    find_program(PARALLAX_PYTHON3 python3)
  endif()
endif()

if(PARALLAX_BUILD_THESIS)
  add_subdirectory(apps/thesis)
  add_subdirectory(apps/catch)
endif()

if(PARALLAX_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(PARALLAX_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()

if(PARALLAX_BUILD_TESTS)
  add_subdirectory(tests)
endif()

if(PARALLAX_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

if(PARALLAX_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
