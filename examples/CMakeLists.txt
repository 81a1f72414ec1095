# Teaching programs: short, one idea each, on the library alone (no helper of apps/).
function(parallax_add_example target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE parallax::parallax parallax_warnings)
endfunction()

parallax_add_example(parallax_servo 00_servo.cpp)
parallax_add_example(parallax_geometry 01_stereo_geometry.cpp)
parallax_add_example(parallax_point_3d 02_stereo_point_3d.cpp)

if(PARALLAX_BUILD_TESTS)
  # Each example runs to its end and says so with its exit code; --help is usage, exit 0.
  foreach(example parallax_servo parallax_geometry parallax_point_3d)
    add_test(NAME ${example}_runs COMMAND ${example})
    add_test(NAME ${example}_help COMMAND ${example} --help)
    set_tests_properties(${example}_help PROPERTIES PASS_REGULAR_EXPRESSION "^usage: ${example}")
  endforeach()
  set_tests_properties(parallax_geometry_runs PROPERTIES
                       PASS_REGULAR_EXPRESSION "summary: condition number")
endif()
