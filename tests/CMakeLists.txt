find_package(GTest REQUIRED)
include(GoogleTest)

# Eigen, GoogleTest and the standard headers every test includes, parsed once for all the
# test executables (a precompiled header the others reuse) instead of once per unit: CI's
# two builds of the tests are its longest stages. The header self-containment check below
# does not use it. PARALLAX_TEST_PCH=OFF builds the tests without it.
option(PARALLAX_TEST_PCH "Build the tests with one shared precompiled header" ON)
if(PARALLAX_TEST_PCH)
  add_library(parallax_test_pch OBJECT pch/pch.cpp)
  target_link_libraries(parallax_test_pch PRIVATE parallax::parallax parallax_warnings GTest::gtest)
  target_precompile_headers(parallax_test_pch PRIVATE <Eigen/Core> <Eigen/Dense> <Eigen/Geometry>
                            <gtest/gtest.h> <algorithm> <array> <cmath> <string> <vector>)
endif()

# One executable per area keeps the build parallel and the link count low.
function(parallax_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE parallax::parallax parallax_warnings GTest::gtest
                        GTest::gtest_main)
  if(PARALLAX_TEST_PCH AND NOT name STREQUAL "test_allocation")  # it builds Eigen otherwise
    target_precompile_headers(${name} REUSE_FROM parallax_test_pch)
  endif()
  # apps/: the thesis application (apps/thesis/) that test_sim_thesis and test_predict_thesis check
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/apps)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

parallax_add_test(test_core core/test_twist.cpp core/test_pinv.cpp core/test_small_matrix.cpp core/test_finite.cpp)
parallax_add_test(test_hand_eye calib/test_hand_eye.cpp)
parallax_add_test(test_camera camera/test_pinhole.cpp camera/test_distortion.cpp camera/test_features.cpp
                  camera/test_stereo_rig.cpp)
parallax_add_test(test_interaction interaction/test_point.cpp interaction/test_stereo.cpp
                  interaction/test_choice.cpp)
parallax_add_test(test_depth depth/test_triangulation.cpp depth/test_fixed.cpp)

# The allocation test defines EIGEN_RUNTIME_NO_MALLOC and needs Eigen's assertions on.
parallax_add_test(test_nonfinite test_nonfinite.cpp)
# The sanitizer pass (PARALLAX_SANITIZE, .ci/run) leaves it to the main build (CI's 30 minutes:
# without the precompiled header it is the costliest unit set there, ≈ 120 s of CPU). What it
# counts is operator new, which the sanitizers do not check; the paths it drives run under
# them in the Servo*, Filters*, Hostile*, Render*, Marker* and Bcap* tests.
if(NOT PARALLAX_SANITIZE)
  parallax_add_test(test_allocation test_allocation.cpp allocation/new_counter.cpp
                    allocation/test_alloc_geometry.cpp allocation/test_alloc_predict.cpp
                    allocation/test_alloc_servo.cpp allocation/test_alloc_vision.cpp
                    allocation/test_alloc_bcap.cpp)
  target_compile_options(test_allocation PRIVATE -UNDEBUG)
  target_compile_definitions(test_allocation PRIVATE EIGEN_RUNTIME_NO_MALLOC)
endif()

# Compile-only and packaging checks: the header self-containment check and the consumer
# projects (their own, unsanitized builds). They prove nothing more under the sanitizers, so
# the sanitizer pass (PARALLAX_SANITIZE, .ci/run) leaves them to the main build.
if(NOT PARALLAX_SANITIZE)
  # Every public header compiles on its own: one generated translation unit per header.
  file(GLOB_RECURSE PARALLAX_PUBLIC_HEADERS RELATIVE ${PROJECT_SOURCE_DIR}/include
       CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/parallax/*.hpp)
  set(header_sources "")
  foreach(header IN LISTS PARALLAX_PUBLIC_HEADERS)
    if(header MATCHES "/detail/")
      continue()
    endif()
    if((header STREQUAL "parallax/vision/opencv.hpp" OR header STREQUAL "parallax/vision/opencv_capture.hpp")
       AND NOT TARGET parallax::opencv)
      continue()  # the optional OpenCV component, checked only where OpenCV is installed
    endif()
    if(header STREQUAL "parallax/vision/apriltag.hpp" AND NOT TARGET parallax::apriltag)
      continue()  # the optional AprilTag component
    endif()
    if(header MATCHES "^parallax/ros2/" AND NOT TARGET parallax::ros2)
      continue()  # the optional ROS 2 component (Cyclone DDS)
    endif()
    if((header STREQUAL "parallax/calib/files.hpp" OR header STREQUAL "parallax/calib/servo_params.hpp")
       AND NOT TARGET parallax::calib)
      continue()  # the optional calibration-file component (yaml-cpp)
    endif()
    if(header STREQUAL "parallax/robot/urdf.hpp" AND NOT TARGET parallax::urdf)
      continue()  # the optional URDF component (urdfdom)
    endif()
    string(MAKE_C_IDENTIFIER "${header}" id)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/headers/${id}.cpp)
    # A deprecated header's own warning is checked by the compat test, not here.
    file(CONFIGURE OUTPUT ${src} CONTENT "#define PARALLAX_NO_DEPRECATED_HEADER_WARNINGS\n#include <${header}>\n#include <${header}>\n")
    list(APPEND header_sources ${src})
  endforeach()
  add_library(parallax_header_check OBJECT ${header_sources})
  target_link_libraries(parallax_header_check PRIVATE parallax::parallax parallax_warnings)
  if(TARGET parallax::opencv)
    target_link_libraries(parallax_header_check PRIVATE parallax::opencv)
  endif()
  if(TARGET parallax::calib)
    target_link_libraries(parallax_header_check PRIVATE parallax::calib)
  endif()
  if(TARGET parallax::urdf)
    target_link_libraries(parallax_header_check PRIVATE parallax::urdf)
  endif()
  if(TARGET parallax::apriltag)
    target_link_libraries(parallax_header_check PRIVATE parallax::apriltag)
  endif()
  if(TARGET parallax::ros2)
    target_link_libraries(parallax_header_check PRIVATE parallax::ros2)
  endif()
  # Built with `all`; the test rebuilds it, so it fails if any header stops compiling alone.
  add_test(NAME header_self_containment
           COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target parallax_header_check)

  # Code written against 0.1 still builds, warned of every renamed spelling.
  get_target_property(parallax_eigen_includes Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME compat_0_1_builds_with_warnings
           COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER}
                   -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/compat/code_0_1.cpp
                   "-DINCLUDES=${PROJECT_SOURCE_DIR}/include;${parallax_eigen_includes}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compat/check_compat.cmake)
  add_test(NAME umbrella_headers_cover_all
           COMMAND ${CMAKE_COMMAND} -DINCLUDE_DIR=${PROJECT_SOURCE_DIR}/include
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_umbrellas.cmake)

  add_subdirectory(consumer)
endif()

parallax_add_test(test_predict predict/test_consistency.cpp predict/test_filters.cpp predict/test_imm.cpp
                  predict/test_turn.cpp predict/test_feature_bank.cpp)
parallax_add_test(test_robot robot/test_serial_chain.cpp robot/test_joint_space.cpp)
parallax_add_test(test_control control/test_limits.cpp)
parallax_add_test(test_servo servo/test_servo.cpp servo/test_servo_partial.cpp
                  servo/test_stereo_point_3d.cpp servo/test_extension.cpp servo/test_ego_history.cpp
                  servo/test_feature_stack.cpp servo/test_pose_check.cpp)
parallax_add_test(test_sim sim/test_target_motion.cpp sim/test_closed_loop.cpp sim/test_render.cpp)
# Sweeps over seeds (the 160-run feature comparison, ≈ 16 s): left to the main build, not built
# by the sanitizer pass; the code they run is there in ClosedLoop.*, StereoPoints3D* and
# FeatureExtension.*.
if(NOT PARALLAX_SANITIZE)
  parallax_add_test(test_sim_sweeps sim/test_feature_compare.cpp)
endif()
# The thesis application's runs (apps/thesis, libparallax_thesis): the §4.2 and §5.6
# experiments, their claims over seeds and the prediction experiment. The sanitizer pass
# (PARALLAX_SANITIZE, .ci/run) leaves them to the main build (CI's 30 minutes): the
# library code they drive runs there in ClosedLoop.*, Render.*, the HostileProperty.* tests
# and the filters' tests.
if(NOT PARALLAX_SANITIZE)
  parallax_add_test(test_sim_thesis sim/test_thesis.cpp sim/test_pixel_loop.cpp
                    sim/test_thesis_predictors.cpp)
  parallax_add_test(test_predict_thesis predict/test_prediction_experiment.cpp)
  target_link_libraries(test_sim_thesis PRIVATE parallax_thesis)
  target_link_libraries(test_predict_thesis PRIVATE parallax_thesis)
endif()
# Every hostile case as a named test and a property test per module; in the
# sanitizer pass like every other test.
parallax_add_test(test_hostile hostile/test_time_sequence.cpp hostile/test_estimators.cpp
                  hostile/test_geometry.cpp hostile/test_control.cpp)
# Images and marker detection.
parallax_add_test(test_vision vision/test_markers.cpp vision/test_pnm.cpp vision/test_marker_set.cpp
                  vision/test_stereo_pairing.cpp)
# Images written by another tool (PIL): the script runs first, as a ctest fixture; without
# python3-pil it exits 77 (skipped) and the tests skip too.
# PARALLAX_PYTHON3 is Debian's python3 (the top-level CMakeLists.txt).
# A fixture: NAME runs SCRIPT ARGS... with Debian's python3 before the tests that require
# FIXTURE; exit code 77 means skipped (its tool is not installed).
function(parallax_tool_fixture name script fixture)
  if(PARALLAX_PYTHON3)
    add_test(NAME ${name} COMMAND ${PARALLAX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/${script} ${ARGN})
    set_tests_properties(${name} PROPERTIES FIXTURES_SETUP ${fixture} SKIP_RETURN_CODE 77)
  endif()
endfunction()
add_executable(test_vision_pil vision/test_pil.cpp)
target_link_libraries(test_vision_pil PRIVATE parallax::parallax parallax_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(test_vision_pil PRIVATE PARALLAX_PIL_DIR="${CMAKE_CURRENT_BINARY_DIR}/pil")
parallax_tool_fixture(vision_pil_images vision/pil_images.py pil_images ${CMAKE_CURRENT_BINARY_DIR}/pil)
gtest_discover_tests(test_vision_pil DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED pil_images)
# Recordings written by OpenCV (python3-opencv): image sequences in the EuRoC layout, read by
# the core; the video files by the OpenCV component below. Skipped without python3-opencv.
add_executable(test_frame_source vision/test_frame_source.cpp)
target_link_libraries(test_frame_source PRIVATE parallax::parallax parallax_warnings GTest::gtest GTest::gtest_main)
target_include_directories(test_frame_source PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(test_frame_source PRIVATE PARALLAX_RECORDINGS_DIR="${CMAKE_CURRENT_BINARY_DIR}/recordings")
parallax_tool_fixture(vision_recordings vision/recordings.py recordings ${CMAKE_CURRENT_BINARY_DIR}/recordings)
gtest_discover_tests(test_frame_source DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED recordings)
# OpenCV's distortion models against the numbers python3-opencv computes (skipped without it).
add_executable(test_camera_opencv camera/test_opencv_distortion.cpp)
target_link_libraries(test_camera_opencv PRIVATE parallax::parallax parallax_warnings GTest::gtest GTest::gtest_main)
target_compile_definitions(test_camera_opencv PRIVATE PARALLAX_OPENCV_DISTORTION_DIR="${CMAKE_CURRENT_BINARY_DIR}/opencv_distortion")
parallax_tool_fixture(camera_opencv_distortion camera/opencv_distortion.py opencv_distortion ${CMAKE_CURRENT_BINARY_DIR}/opencv_distortion)
gtest_discover_tests(test_camera_opencv DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED opencv_distortion)
# The optional OpenCV component, where OpenCV is installed (CI installs it).
if(TARGET parallax::opencv)
  add_executable(test_vision_opencv vision/test_opencv.cpp)
  target_link_libraries(test_vision_opencv PRIVATE parallax::opencv parallax_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_vision_opencv PRIVATE PARALLAX_PIL_DIR="${CMAKE_CURRENT_BINARY_DIR}/pil")
  gtest_discover_tests(test_vision_opencv DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED pil_images)
  add_executable(test_vision_capture vision/test_capture.cpp)
  target_link_libraries(test_vision_capture PRIVATE parallax::opencv parallax_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(test_vision_capture PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_vision_capture PRIVATE PARALLAX_RECORDINGS_DIR="${CMAKE_CURRENT_BINARY_DIR}/recordings")
  gtest_discover_tests(test_vision_capture DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED recordings)
endif()
# The optional AprilTag component, where libapriltag-dev is installed (CI installs it): tags
# drawn from the family's code words and detected by python3-apriltag too (a fixture script;
# skipped without python3-apriltag).
if(TARGET parallax::apriltag)
  add_executable(test_vision_apriltag vision/test_apriltag.cpp)
  target_link_libraries(test_vision_apriltag PRIVATE parallax::apriltag parallax_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_vision_apriltag PRIVATE PARALLAX_APRILTAG_DIR="${CMAKE_CURRENT_BINARY_DIR}/apriltag")
  parallax_tool_fixture(vision_apriltag_images vision/apriltag_images.py apriltag_images ${CMAKE_CURRENT_BINARY_DIR}/apriltag)
  gtest_discover_tests(test_vision_apriltag DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED apriltag_images)
endif()
# The optional ROS 2 component, where Cyclone DDS is installed (CI installs it). Each test
# program runs in its own DDS domain on loopback only (cyclonedds_loopback.xml), so parallel
# tests cannot cross-talk and nothing leaves the machine.
if(TARGET parallax::ros2)
  set(PARALLAX_ROS2_TEST_ENV "CYCLONEDDS_URI=file://${CMAKE_CURRENT_SOURCE_DIR}/ros2/cyclonedds_loopback.xml")
  add_executable(test_ros2 ros2/test_ros2_names.cpp ros2/test_ros2_cdr.cpp ros2/test_ros2_topics.cpp
                         ros2/test_ros2_convert.cpp ros2/test_ros2_lab_topics.cpp allocation/new_counter.cpp
                         ros2/test_ros2_graph.cpp)
  target_link_libraries(test_ros2 PRIVATE parallax::ros2 parallax_warnings GTest::gtest GTest::gtest_main)
  target_include_directories(test_ros2 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(test_ros2 DISCOVERY_TIMEOUT 60
                       PROPERTIES ENVIRONMENT "${PARALLAX_ROS2_TEST_ENV};ROS_DOMAIN_ID=61")
  # Two processes on one topic: Parallax's writer, and a reader that decodes the bytes with
  # the .msg layout only.
  add_executable(ros2_peer ros2/ros2_peer.cpp)
  target_link_libraries(ros2_peer PRIVATE parallax::ros2 parallax_warnings)
  target_include_directories(ros2_peer PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  if(PARALLAX_PYTHON3)
    add_test(NAME ros2_two_processes
             COMMAND ${PARALLAX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/ros2/check_two_processes.py
                     $<TARGET_FILE:ros2_peer>)
    set_tests_properties(ros2_two_processes PROPERTIES TIMEOUT 120
                         ENVIRONMENT "${PARALLAX_ROS2_TEST_ENV};ROS_DOMAIN_ID=62")
  endif()
  # parallax_servo_node between parallax_vision and a subscriber built from the .msg only:
  # reading the vision node's features, the cameras' images (parallax_vision
  # --publish-images, beside a node whose calibration disagrees with their camera_info); and
  # commanding joint velocities to a simulated ros2_control arm, the loop closed over DDS.
  if(TARGET parallax_servo_node)
    # name|input|truth port|DDS domain
    foreach(case_text "servo_node|features|27647|68" "servo_node_images|images|27648|69"
                      "servo_node_joints|joints|27630|71")
      string(REPLACE "|" ";" case_fields "${case_text}")
      list(GET case_fields 0 name)
      list(GET case_fields 1 input)
      list(GET case_fields 2 port)
      list(GET case_fields 3 domain)
      add_test(NAME example_${name}
               COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/check_servo_node.sh
                       $<TARGET_FILE_DIR:parallax_robot> $<TARGET_FILE:ros2_peer>
                       ${PROJECT_BINARY_DIR}/apps/${name} ${port} ${input})
      set_tests_properties(example_${name} PROPERTIES TIMEOUT 120
        PASS_REGULAR_EXPRESSION "servo node: passed"
        ENVIRONMENT "${PARALLAX_ROS2_TEST_ENV};ROS_DOMAIN_ID=${domain}")
    endforeach()
    # AprilTags in mono8 images: a drawn tag image (the apriltag_images fixture) as a stereo
    # pair; skipped (77) without the drawings.
    if(TARGET parallax::apriltag)
      add_test(NAME example_servo_node_apriltag
               COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/check_servo_node.sh
                       $<TARGET_FILE_DIR:parallax_robot> $<TARGET_FILE:ros2_peer>
                       ${PROJECT_BINARY_DIR}/apps/servo_node_apriltag 27631 apriltag)
      set_tests_properties(example_servo_node_apriltag PROPERTIES TIMEOUT 120
        SKIP_RETURN_CODE 77 FIXTURES_REQUIRED apriltag_images
        ENVIRONMENT "${PARALLAX_ROS2_TEST_ENV};ROS_DOMAIN_ID=72;TAG_IMAGES=${CMAKE_CURRENT_BINARY_DIR}/apriltag")
    endif()
  endif()
  # The lab's three-process grasp, its vision-killed fault and a writer of the wrong type
  # with the features and joints as ROS 2 topics (apps/: the UDP cases are example_lab_*),
  # ros2_peer reading the robot's twist or offering the wrong type; each case its own ports
  # and DDS domain.
  if(TARGET parallax_robot)
    # case|ports base (base .. base + 4, free in 27600-27699)|DDS domain
    foreach(case_text "grasp_dds|27605|65" "vision_killed_dds|27623|66" "type_mismatch_dds|27642|67")
      string(REPLACE "|" ";" case_fields "${case_text}")
      list(GET case_fields 0 case)
      list(GET case_fields 1 port)
      list(GET case_fields 2 domain)
      add_test(NAME example_lab_${case}
               COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/check_lab.sh
                       $<TARGET_FILE_DIR:parallax_robot> ${PROJECT_BINARY_DIR}/apps/lab ${port} ${case})
      set(lab_env "${PARALLAX_ROS2_TEST_ENV};ROS_DOMAIN_ID=${domain};ROS2_PEER=$<TARGET_FILE:ros2_peer>")
      if(case STREQUAL "grasp_dds" AND TARGET parallax::calib)
        # the robot's servo from the lab's parameter file (the scene's own values)
        list(APPEND lab_env "LAB_PARAMS=${PROJECT_SOURCE_DIR}/apps/data/lab_servo.yaml")
      endif()
      set_tests_properties(example_lab_${case} PROPERTIES TIMEOUT 120
        PASS_REGULAR_EXPRESSION "lab: ${case} passed" ENVIRONMENT "${lab_env}")
    endforeach()
  endif()
endif()
# The optional calibration-file component, where yaml-cpp is installed (CI installs
# it). Files written by OpenCV's own FileStorage (python3-opencv) and in camera_calibration's
# layout come from a fixture script; without python3-opencv it exits 77 and those tests skip.
if(TARGET parallax::calib)
  add_executable(test_calib calib/test_files.cpp calib/test_servo_params.cpp)
  target_link_libraries(test_calib PRIVATE parallax::calib parallax_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_calib PRIVATE PARALLAX_CALIB_DIR="${CMAKE_CURRENT_BINARY_DIR}/calib_files"
                             PARALLAX_REAL_DIR="${PROJECT_SOURCE_DIR}/../shared/real"
                             PARALLAX_PYTHON3="${PARALLAX_PYTHON3}")
  parallax_tool_fixture(calib_tool_files calib/tool_files.py calib_files ${CMAKE_CURRENT_BINARY_DIR}/calib_files)
  # Hand-eye stations and cv2.calibrateHandEye's solutions of them.
  parallax_tool_fixture(calib_hand_eye_files calib/opencv_hand_eye.py hand_eye_files ${CMAKE_CURRENT_BINARY_DIR}/hand_eye_files)
  target_compile_definitions(test_calib PRIVATE PARALLAX_HAND_EYE_DIR="${CMAKE_CURRENT_BINARY_DIR}/hand_eye_files")
  # With the ROS 2 component, a real camera_calibration file is also read as the CameraInfo a
  # driver publishes from it.
  if(TARGET parallax::ros2)
    target_link_libraries(test_calib PRIVATE parallax::ros2)
    target_compile_definitions(test_calib PRIVATE PARALLAX_TEST_ROS2)
  endif()
  gtest_discover_tests(test_calib DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED "calib_files;hand_eye_files")
endif()
# The optional URDF component, where urdfdom is installed (CI installs it). The
# fixtures compute forward kinematics from the XML with numpy, independently of urdfdom.
if(TARGET parallax::urdf)
  add_executable(test_urdf robot/test_urdf.cpp)
  target_link_libraries(test_urdf PRIVATE parallax::urdf parallax_warnings GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_urdf PRIVATE PARALLAX_ROBOTS_DIR="${PROJECT_SOURCE_DIR}/robots"
                             PARALLAX_URDF_FK_DIR="${CMAKE_CURRENT_BINARY_DIR}/urdf_fk")
  set(robots ${PROJECT_SOURCE_DIR}/robots)
  set(fk ${CMAKE_CURRENT_BINARY_DIR}/urdf_fk)
  file(MAKE_DIRECTORY ${fk})
  parallax_tool_fixture(urdf_fk_seven_dof_arm robot/urdf_fk.py urdf_fk ${robots}/seven_dof_arm.urdf
                        base_link tool0 ${fk}/seven_dof_arm.fk)
  parallax_tool_fixture(urdf_fk_prismatic_gantry robot/urdf_fk.py urdf_fk ${robots}/prismatic_gantry.urdf
                        world tip ${fk}/prismatic_gantry.fk)
  gtest_discover_tests(test_urdf DISCOVERY_TIMEOUT 60 PROPERTIES FIXTURES_REQUIRED urdf_fk)
endif()
parallax_add_test(test_io io/test_codecs.cpp io/test_udp.cpp io/test_feature_channel.cpp io/test_writer.cpp)
# The b-CAP session against the simulated RC8 (no Eigen in this target: cheap to build).
parallax_add_test(test_bcap io/test_bcap_session.cpp io/test_rc8_sim.cpp)

# The catch Monte Carlo (apps/catch, libparallax_catch_runs): its summary, shards and
# recorded trajectories; parallax_catch's shards against one run in apps/CMakeLists.txt.
if(TARGET parallax_catch_runs)
  parallax_add_test(test_catch catch/test_catch.cpp)
  target_link_libraries(test_catch PRIVATE parallax_catch_runs)
endif()

# The Python module (python/, pytest): the same numbers as the C++ library, to the bit, against
# reference.cpp run on the same inputs; independent checks; errors as exceptions. Not added
# without the module or without python3-pytest (configure says so).
if(PARALLAX_PYTHON_PATH)
  execute_process(COMMAND ${PARALLAX_PYTHON_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE parallax_have_pytest OUTPUT_QUIET ERROR_QUIET)
  if(parallax_have_pytest EQUAL 0)
    add_executable(parallax_python_reference python/reference.cpp)
    target_link_libraries(parallax_python_reference PRIVATE parallax parallax_warnings)
    if(PARALLAX_BUILD_THESIS)  # the catch runs (parallax.catch_run)
      target_link_libraries(parallax_python_reference PRIVATE parallax_catch_runs)
      target_compile_definitions(parallax_python_reference PRIVATE PARALLAX_REFERENCE_CATCH)
    endif()
    add_test(NAME python_bindings
             COMMAND ${PARALLAX_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_bindings PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PARALLAX_PYTHON_PATH};PARALLAX_PYTHON_REFERENCE=$<TARGET_FILE:parallax_python_reference>;PARALLAX_APRILTAG_DIR=${CMAKE_CURRENT_BINARY_DIR}/apriltag")
    if(TARGET parallax::apriltag)  # the tag images drawn and detected by python3-apriltag
      set_tests_properties(python_bindings PROPERTIES FIXTURES_REQUIRED apriltag_images)
    endif()
    # The Python examples run as a user would run them (the plot only with python3-matplotlib).
    execute_process(COMMAND ${PARALLAX_PYTHON_EXECUTABLE} -c "import matplotlib"
                    RESULT_VARIABLE parallax_have_matplotlib OUTPUT_QUIET ERROR_QUIET)
    foreach(example ibvs_classic stereo_tracking)
      set(plot)
      if(parallax_have_matplotlib EQUAL 0)
        set(plot ${CMAKE_CURRENT_BINARY_DIR}/${example}.png)
      endif()
      add_test(NAME example_python_${example}
               COMMAND ${PARALLAX_PYTHON_EXECUTABLE}
                       ${PROJECT_SOURCE_DIR}/examples/python/${example}.py ${plot})
      set_tests_properties(example_python_${example} PROPERTIES
                           ENVIRONMENT "PYTHONPATH=${PARALLAX_PYTHON_PATH}")
    endforeach()
    # The detector on an image file (drawn by PIL when none is given; skipped without PIL).
    add_test(NAME example_python_detect_markers
             COMMAND ${PARALLAX_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/detect_markers.py
                     --out ${CMAKE_CURRENT_BINARY_DIR}/detect_markers.png)
    set_tests_properties(example_python_detect_markers PROPERTIES
                         ENVIRONMENT "PYTHONPATH=${PARALLAX_PYTHON_PATH}" SKIP_RETURN_CODE 77)
  else()
    message(STATUS "parallax: python3-pytest or python3-numpy not found: the Python module's tests are not run")
  endif()
endif()
