# Every public header is included by one of the four umbrellas, parallax.hpp (the library),
# io.hpp (POSIX sockets), sim.hpp (the simulator) or vision.hpp (images), as parallax.hpp's
# comment says.
# Usage: cmake -DINCLUDE_DIR=<project>/include -P check_umbrellas.cmake
file(GLOB_RECURSE headers RELATIVE ${INCLUDE_DIR} ${INCLUDE_DIR}/parallax/*.hpp)
set(umbrella_text "")
foreach(u parallax.hpp io.hpp sim.hpp vision.hpp)
  file(READ ${INCLUDE_DIR}/parallax/${u} text)
  string(APPEND umbrella_text "${text}")
endforeach()
set(missing "")
foreach(h IN LISTS headers)
  # opencv.hpp, opencv_capture.hpp, apriltag.hpp, calib/files.hpp, robot/urdf.hpp and ros2/ are
  # optional components (OpenCV, AprilTag, yaml-cpp, urdfdom, Cyclone DDS): no umbrella may
  # include them.
  if(h MATCHES "/detail/" OR h MATCHES "^parallax/(parallax|io|sim|vision)\\.hpp$" OR
     h STREQUAL "parallax/vision/opencv.hpp" OR h STREQUAL "parallax/vision/opencv_capture.hpp" OR
     h STREQUAL "parallax/vision/apriltag.hpp" OR
     h STREQUAL "parallax/calib/files.hpp" OR h STREQUAL "parallax/calib/servo_params.hpp" OR
     h STREQUAL "parallax/robot/urdf.hpp" OR h MATCHES "^parallax/ros2/")
    continue()
  endif()
  file(READ ${INCLUDE_DIR}/${h} header_text)
  if(header_text MATCHES "/// Deprecated header")
    continue()  # kept for code written against an older version; includes its replacement
  endif()
  string(FIND "${umbrella_text}" "#include \"${h}\"" at)
  if(at EQUAL -1)
    list(APPEND missing ${h})
  endif()
endforeach()
if(missing)
  message(FATAL_ERROR "public headers no umbrella includes: ${missing}")
endif()
message(STATUS "umbrellas cover every public header")
