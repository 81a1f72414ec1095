# The shipped programs and their shared helpers (cli.hpp, codec_names.hpp, …); the thesis's
# scenes and tables are apps/thesis/ (libparallax_thesis).
function(parallax_add_app target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE parallax::parallax parallax_warnings)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # thesis/, cli.hpp
  if(PARALLAX_INSTALL)
    install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endfunction()

parallax_add_app(parallax_predictors predictors.cpp)
parallax_add_app(parallax_demo demo.cpp)
parallax_add_app(parallax_stream stream.cpp)
target_link_libraries(parallax_predictors PRIVATE parallax_thesis)
target_link_libraries(parallax_demo PRIVATE parallax_thesis)
target_sources(parallax_demo PRIVATE demo_from_pixels.cpp)  # --from-pixels, its own unit
target_link_libraries(parallax_stream PRIVATE parallax_thesis)
# The catch Monte Carlo; its runs are libparallax_catch_runs (apps/catch/).
parallax_add_app(parallax_catch catch.cpp)
target_link_libraries(parallax_catch PRIVATE parallax_catch_runs)
parallax_add_app(parallax_receive receive.cpp)
parallax_add_app(parallax_feature_loop feature_loop.cpp)
parallax_add_app(parallax_pixels pixels.cpp)
parallax_add_app(parallax_rc8_sim rc8_sim.cpp)
# The thesis's two PCs as processes (with parallax_rc8_sim: three).
parallax_add_app(parallax_vision vision.cpp)
parallax_add_app(parallax_robot robot.cpp)
parallax_add_app(parallax_relay relay.cpp)
target_link_libraries(parallax_vision PRIVATE parallax_thesis)
target_link_libraries(parallax_robot PRIVATE parallax_thesis)
target_sources(parallax_robot PRIVATE robot_servo.cpp)  # the servo, its own unit
if(TARGET parallax::calib)  # --params: a servo parameter file (yaml-cpp)
  target_link_libraries(parallax_robot PRIVATE parallax::calib)
  target_compile_definitions(parallax_robot PRIVATE PARALLAX_ROBOT_PARAMS=1)
endif()
# The servo as a ROS 2 node: needs both the ROS 2 and the calibration-file components.
if(TARGET parallax::ros2 AND TARGET parallax::calib)
  parallax_add_app(parallax_servo_node servo_node.cpp)
  target_sources(parallax_servo_node PRIVATE servo_node_banks.cpp servo_node_input.cpp
                                             servo_node_output.cpp)
  find_package(Threads REQUIRED)  # the image thread
  target_link_libraries(parallax_servo_node PRIVATE parallax::ros2 parallax::calib Threads::Threads)
  if(TARGET parallax::urdf)  # output.robot: a URDF file
    target_link_libraries(parallax_servo_node PRIVATE parallax::urdf)
    target_compile_definitions(parallax_servo_node PRIVATE PARALLAX_HAVE_URDF=1)
  endif()
  if(TARGET parallax::apriltag)  # input.target: apriltag
    target_link_libraries(parallax_servo_node PRIVATE parallax::apriltag)
  endif()
else()
  message(STATUS "parallax: parallax_servo_node needs Cyclone DDS and yaml-cpp: not built")
endif()
if(TARGET parallax::ros2)  # --transport dds: the lab's links as ROS 2 topics
  target_link_libraries(parallax_vision PRIVATE parallax::ros2)
  target_link_libraries(parallax_robot PRIVATE parallax::ros2)
endif()
if(TARGET parallax::opencv)
  target_link_libraries(parallax_pixels PRIVATE parallax::opencv)  # PNG, JPEG, ...
endif()
if(TARGET parallax::apriltag)
  target_link_libraries(parallax_pixels PRIVATE parallax::apriltag)  # --target apriltag
  target_link_libraries(parallax_vision PRIVATE parallax::apriltag)
endif()
if(TARGET parallax::opencv)
  target_link_libraries(parallax_vision PRIVATE parallax::opencv)  # video and V4L2 sources
endif()
# Calibration steps on files (hand-eye), on the calibration-file component.
if(TARGET parallax::calib)
  parallax_add_app(parallax_calibrate calibrate.cpp)
  target_link_libraries(parallax_calibrate PRIVATE parallax::calib)
else()
  message(STATUS "parallax: parallax_calibrate needs yaml-cpp: not built")
endif()
# 08: your own cameras and robot, on the two optional components.
if(TARGET parallax::calib AND TARGET parallax::urdf)
  parallax_add_app(parallax_own_robot own_robot.cpp)
  target_sources(parallax_own_robot PRIVATE own_robot_servo.cpp)
  target_link_libraries(parallax_own_robot PRIVATE parallax::calib parallax::urdf)
else()
  message(STATUS "parallax: parallax_own_robot needs yaml-cpp and urdfdom: not built")
endif()

if(PARALLAX_BUILD_TESTS)
  # The multi-process tests use fixed loopback ports 27600-27699: below Linux's ephemeral range
  # (32768-60999), so that no socket another test opens (port 0, a client's source port) can
  # take one of them while they run.
  # The programs must run; the predictor program's CSV must have the documented shape.
  add_test(NAME example_predictors_csv
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_predictors>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/predictors_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_predictors_csv.cmake)
  add_test(NAME example_demo_csv
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_demo>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/demo_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_demo_csv.cmake)
  # --from-pixels: the 5.6 runs from rendered images; about 20 s on one core.
  add_test(NAME example_demo_from_pixels
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_demo>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/demo_pixels_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_demo_pixels.cmake)
  # The catch Monte Carlo: two shards merged equal one run, byte for byte.
  add_test(NAME example_catch_shards
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_catch>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/catch_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_catch_shards.cmake)
  # scripts/plot_catch.py's figures from a short run (skipped without python3-matplotlib).
  if(PARALLAX_PYTHON3)
    add_test(NAME example_plot_catch
             COMMAND ${PARALLAX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_plot_catch.py
                     $<TARGET_FILE:parallax_catch> ${PROJECT_SOURCE_DIR}/scripts/plot_catch.py
                     ${CMAKE_CURRENT_BINARY_DIR}/plot_catch_out)
    set_tests_properties(example_plot_catch PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  # The catch targets the default servo meets, on 200 scenarios a rig (≈ 30 s of CPU).
  add_test(NAME example_catch_targets
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_catch>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/catch_targets_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_catch_targets.cmake)
  set_tests_properties(example_catch_targets PROPERTIES PROCESSORS 2)
  # The same from rendered images, on 200 scenarios a rig (≈ 310 s of CPU).
  add_test(NAME example_catch_targets_pixels
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_catch>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/catch_targets_pixels_out -DFROM_PIXELS=ON
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_catch_targets.cmake)
  set_tests_properties(example_catch_targets_pixels PROPERTIES PROCESSORS 2)
  add_test(NAME example_stream_receive
           COMMAND ${CMAKE_COMMAND} -DSTREAM=$<TARGET_FILE:parallax_stream>
                   -DRECEIVE=$<TARGET_FILE:parallax_receive> -DPORT=27613
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/stream_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_stream.cmake)
  set_tests_properties(example_stream_receive PROPERTIES RUN_SERIAL TRUE)
  add_test(NAME example_feature_loop
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_feature_loop>
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/feature_loop_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_feature_loop.cmake)
  set_tests_properties(example_feature_loop PROPERTIES RUN_SERIAL TRUE)
  # parallax_pixels: detect on PIL's images (tests/vision/pil_images.py, a fixture
  # of tests/) gives PIL's centres; evaluate writes detection.csv with the documented columns.
  add_test(NAME example_pixels
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_pixels>
                   -DPIL=${PROJECT_BINARY_DIR}/tests/pil -DOUT=${CMAKE_CURRENT_BINARY_DIR}/pixels_out
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_pixels.cmake)
  set_tests_properties(example_pixels PROPERTIES FIXTURES_REQUIRED pil_images)
  # parallax_vision from two Motion-JPEG videos that cv2.VideoWriter made of its own recording:
  # every pair sent at the recorded times, the points within 0.5 px of the rendered run's.
  if(TARGET parallax::opencv AND PARALLAX_PYTHON3)
    add_test(NAME example_vision_video
             COMMAND ${PARALLAX_PYTHON3} ${PROJECT_SOURCE_DIR}/tests/tools/check_vision_video.py
                     $<TARGET_FILE:parallax_vision> ${CMAKE_CURRENT_BINARY_DIR}/vision_video 27620)
    set_tests_properties(example_vision_video PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  endif()
  # parallax_pixels detect --target apriltag on the tags drawn by tests/vision/apriltag_images.py:
  # the header, every drawn tag and corner within 0.25 px of the truth, a bad family refused.
  if(TARGET parallax::apriltag AND PARALLAX_PYTHON3)
    add_test(NAME example_pixels_apriltag
             COMMAND ${PARALLAX_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_pixels_apriltag.py
                     $<TARGET_FILE:parallax_pixels> ${PROJECT_BINARY_DIR}/tests/apriltag)
    set_tests_properties(example_pixels_apriltag PROPERTIES FIXTURES_REQUIRED apriltag_images
                         SKIP_RETURN_CODE 77)
  endif()
  if(TARGET parallax_own_robot)
    add_test(NAME example_own_robot
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_own_robot> -DSRC=${PROJECT_SOURCE_DIR}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_own_robot.cmake)
  endif()
  # parallax_calibrate hand-eye on the stations of tests/calib/opencv_hand_eye.py: the pose it
  # writes equals cv2.calibrateHandEye's (Park-Martin) to 1e-9.
  if(TARGET parallax_calibrate AND PARALLAX_PYTHON3)
    add_test(NAME example_calibrate_hand_eye
             COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:parallax_calibrate>
                     -DIN=${PROJECT_BINARY_DIR}/tests/hand_eye_files
                     -DOUT=${CMAKE_CURRENT_BINARY_DIR}/calibrate_out -DPY=${PARALLAX_PYTHON3}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/check_calibrate.cmake)
    set_tests_properties(example_calibrate_hand_eye PROPERTIES FIXTURES_REQUIRED hand_eye_files)
  endif()
  # Tool manners: --help, unknown options, bad values, --out parents, signals.
  # parallax_stream's b-CAP session against parallax_rc8_sim, one fault a test.
  set(bcap_port 27650)
  foreach(case session sigint error buf_full frozen killed tcp_session tcp_killed denso_python)
    add_test(NAME example_bcap_${case}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/check_bcap_session.sh
                     $<TARGET_FILE_DIR:parallax_stream> ${CMAKE_CURRENT_BINARY_DIR}/bcap_session ${bcap_port} ${case})
    set_tests_properties(example_bcap_${case} PROPERTIES TIMEOUT 60
                         PASS_REGULAR_EXPRESSION "bcap session: ${case} passed")
    math(EXPR bcap_port "${bcap_port} + 1")
  endforeach()
  # The thesis's two-PC system as three processes (rc8 simulator, robot, vision), the
  # grasp beside the in-process run, its faults, and the grasp from a recording of the rendered
  # cameras; one case a test, ports base .. base + 4.
  set(lab_port 27660)
  foreach(case grasp vision_killed lossy robot_sigint rc8_killed replay)
    add_test(NAME example_lab_${case}
             COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/check_lab.sh
                     $<TARGET_FILE_DIR:parallax_robot> ${CMAKE_CURRENT_BINARY_DIR}/lab ${lab_port} ${case})
    set_tests_properties(example_lab_${case} PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "lab: ${case} passed")
    math(EXPR lab_port "${lab_port} + 6")
  endforeach()
  add_test(NAME example_tool_manners
           COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/check_tool_manners.sh
                   $<TARGET_FILE_DIR:parallax_demo> ${CMAKE_CURRENT_BINARY_DIR}/tool_manners 27640)
  set_tests_properties(example_tool_manners PROPERTIES RUN_SERIAL TRUE TIMEOUT 300
                       PASS_REGULAR_EXPRESSION "tool manners: all checks passed")
endif()
