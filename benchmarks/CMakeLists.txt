find_package(benchmark REQUIRED)

function(parallax_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE parallax::parallax parallax_warnings benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                             ${PROJECT_SOURCE_DIR}/apps)  # bench_servo: apps/thesis/
  # ctest runs each benchmark once, briefly, only to see that it works: never a timed test.
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
endfunction()

parallax_add_benchmark(bench_geometry)
parallax_add_benchmark(bench_predict)
parallax_add_benchmark(bench_servo)
target_link_libraries(bench_servo PRIVATE parallax_thesis)
# Marker detection, beside OpenCV's usual pipeline where OpenCV is installed.
parallax_add_benchmark(bench_vision)
if(TARGET parallax::opencv)
  target_link_libraries(bench_vision PRIVATE parallax::opencv)
endif()
if(TARGET parallax::apriltag)
  # beside AprilTag detection; apriltag-utils has image_u8_destroy, for the drawn tags
  target_link_libraries(bench_vision PRIVATE parallax::apriltag apriltag::apriltag-utils)
endif()

# Publish → receive latency over DDS beside the UDP link, where the ROS 2 component is built;
# the smoke run on loopback only, in its own DDS domain.
if(TARGET parallax::ros2)
  add_executable(bench_ros2 bench_ros2.cpp)
  target_link_libraries(bench_ros2 PRIVATE parallax::ros2 parallax_warnings benchmark::benchmark)
  # paced runs of fixed sample counts: the smoke run takes --quick's 100 twists and 10 pairs
  add_test(NAME bench_ros2_smoke COMMAND bench_ros2 --quick)
  set_tests_properties(bench_ros2_smoke PROPERTIES ENVIRONMENT
    "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/tests/ros2/cyclonedds_loopback.xml;ROS_DOMAIN_ID=63")
endif()

# Worst-case latency harness (steady clock, not Google Benchmark): ctest runs it briefly.
add_executable(latency_stereo latency_stereo.cpp)
target_link_libraries(latency_stereo PRIVATE parallax::parallax parallax_warnings)
add_test(NAME latency_stereo_smoke COMMAND latency_stereo --cycles 20000)
add_test(NAME latency_stereo_kf_smoke COMMAND latency_stereo --cycles 20000 --predictor kf)

# The ViSP peer benchmark, only where ViSP is installed (Debian: libvisp-dev).
# Not under the sanitizers: it replaces malloc to count allocations, which ASan owns.
if(NOT PARALLAX_SANITIZE)
  find_package(VISP QUIET COMPONENTS visp_core visp_visual_features visp_vs)
endif()
if(VISP_FOUND AND NOT PARALLAX_SANITIZE)
  add_executable(bench_peer_visp bench_peer_visp.cpp)
  target_include_directories(bench_peer_visp SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  target_include_directories(bench_peer_visp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(bench_peer_visp PRIVATE parallax::parallax parallax_warnings
                        benchmark::benchmark ${VISP_LIBRARIES})
  # Checks that ViSP and Parallax give the same twist (exit 1 if not), then runs briefly:
  # a smoke test of equal outputs, never a speed assertion.
  add_test(NAME bench_peer_visp_smoke COMMAND bench_peer_visp --benchmark_min_time=0.01)
  message(STATUS "parallax: ViSP ${VISP_VERSION} found, building bench_peer_visp")
else()
  message(STATUS "parallax: ViSP not found (Debian: libvisp-dev), bench_peer_visp not built")
endif()
