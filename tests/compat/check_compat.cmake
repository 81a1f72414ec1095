# Compiles tests/compat/code_0_1.cpp (0.1's spellings) and checks that it builds and that the
# compiler's warnings name every new spelling.
# Usage: cmake -DCXX=<compiler> -DSRC=<file> -DINCLUDES="<dir>;<dir>" -P check_compat.cmake
set(args -std=c++17 -fsyntax-only -Wall -Wextra)
foreach(dir IN LISTS INCLUDES)
  list(APPEND args -I${dir})
endforeach()
execute_process(COMMAND ${CXX} ${args} ${SRC} RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE out)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "0.1 code does not build:\n${out}")
endif()
foreach(expected "parallax/servo/servo.hpp" "parallax::servo::Servo" "parallax::servo::StereoPoints"
                 "parallax::servo::MonoPoints" "parallax::servo::ServoState"
                 "name the filter class: KalmanFilter" "use KalmanGain" "use ImagePoints"
                 "parallax::robot::JointLimits" "use parallax::depth::Fixed" "parallax/sim/rc8_sim.hpp" "parallax::sim::Rc8Sim" "name codecs in the program" "parse codec names in the program"
                 "framed::StereoFeatures is now StereoPixels"
                 "parallax::depth::stereo_marker_features" "parallax::depth::PairStatus")
  string(FIND "${out}" "${expected}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "no deprecation warning names ${expected}:\n${out}")
  endif()
endforeach()
message(STATUS "0.1 code builds, and the warnings name the new spellings")
