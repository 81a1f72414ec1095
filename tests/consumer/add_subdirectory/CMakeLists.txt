cmake_minimum_required(VERSION 3.21)
project(parallax_consumer_add_subdirectory LANGUAGES CXX)
add_subdirectory(${PARALLAX_SOURCE_DIR} parallax)
# A subproject gets only the target: no tests, examples, benchmarks or install rules.
foreach(target parallax_predictors parallax_demo bench_geometry test_core parallax_example_01)
  if(TARGET ${target})
    message(FATAL_ERROR "add_subdirectory(parallax) defined ${target}")
  endif()
endforeach()
add_executable(consumer ${CMAKE_CURRENT_SOURCE_DIR}/../common/consumer.cpp)
target_link_libraries(consumer PRIVATE parallax::parallax)
# The version macros must say what the build says (include/parallax/version.hpp is the source).
target_compile_definitions(consumer PRIVATE EXPECTED_VERSION="${EXPECTED_VERSION}")
