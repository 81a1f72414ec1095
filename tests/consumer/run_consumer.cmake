# Configures, builds and runs one consumer project; fails on the first step that fails.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer step failed (${rc}): ${ARGN}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(extra "")
if(MODE STREQUAL "components" OR MODE STREQUAL "deb")
  # The optional components from an installation: `cmake --install` into a staging prefix,
  # or the .deb that `cpack -G DEB` makes, unpacked as dpkg would install it.
  if(MODE STREQUAL "components")
    set(prefix ${WORK_DIR}/stage)
    run(${CMAKE_COMMAND} --install ${PARALLAX_BINARY_DIR} --prefix ${prefix})
  else()
    run(${CPACK_COMMAND} -G DEB --config ${PARALLAX_BINARY_DIR}/CPackConfig.cmake -B ${WORK_DIR}/pkg)
    file(GLOB debs ${WORK_DIR}/pkg/parallax_*.deb)
    list(LENGTH debs n)
    if(NOT n EQUAL 1)
      message(FATAL_ERROR "cpack -G DEB made ${n} packages in ${WORK_DIR}/pkg, expected 1")
    endif()
    execute_process(COMMAND dpkg-deb --field ${debs} Package Version Depends OUTPUT_VARIABLE fields)
    message(STATUS "${debs}:\n${fields}")
    if(NOT fields MATCHES "Version: ${EXPECTED_VERSION}" OR NOT fields MATCHES "libeigen3-dev")
      message(FATAL_ERROR "unexpected control fields:\n${fields}")
    endif()
    run(dpkg-deb -x ${debs} ${WORK_DIR}/root)
    set(prefix ${WORK_DIR}/root/usr)
    # The programs are in it and answer --version.
    execute_process(COMMAND ${prefix}/bin/parallax_demo --version OUTPUT_VARIABLE v RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0 OR NOT v MATCHES "parallax_demo \\(parallax ${EXPECTED_VERSION}\\)")
      message(FATAL_ERROR "the packaged parallax_demo --version: exit ${rc}, '${v}'")
    endif()
  endif()
  foreach(f share/cmake/parallax/parallax_calibTargets.cmake share/cmake/parallax/parallax_urdfTargets.cmake
            bin/parallax_calibrate include/parallax/calib/files.hpp)
    if(NOT EXISTS ${prefix}/${f})
      message(FATAL_ERROR "the installation has no ${f}")
    endif()
  endforeach()
  run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_PREFIX_PATH=${prefix}
      -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release)
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
  execute_process(COMMAND ${WORK_DIR}/build/consumer WORKING_DIRECTORY ${WORK_DIR}/build RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the components consumer failed (${rc})")
  endif()
  # A component whose dependency the consumer cannot find fails, naming the Debian package; a
  # name that is no component fails, naming the components.
  file(WRITE ${WORK_DIR}/missing/CMakeLists.txt
       "cmake_minimum_required(VERSION 3.21)\nproject(missing LANGUAGES CXX)\n"
       "find_package(parallax REQUIRED COMPONENTS \${WANT})\n")
  # Each case: component|flag|what the failure must name.
  set(cases "calib|-DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=TRUE|apt-get install libyaml-cpp-dev"
            "urdf|-DCMAKE_DISABLE_FIND_PACKAGE_urdfdom=TRUE|apt-get install liburdfdom-dev"
            "nosuch|-DUNUSED=1|'nosuch' is not a parallax component")
  if(EXISTS ${prefix}/share/cmake/parallax/parallax_apriltagTargets.cmake)
    list(APPEND cases
         "apriltag|-DCMAKE_DISABLE_FIND_PACKAGE_apriltag=TRUE|apt-get install libapriltag-dev")
  endif()
  if(EXISTS ${prefix}/share/cmake/parallax/parallax_ros2Targets.cmake)
    list(APPEND cases
         "ros2|-DCMAKE_DISABLE_FIND_PACKAGE_CycloneDDS=TRUE|apt-get install cyclonedds-dev")
  endif()
  foreach(case_text IN LISTS cases)
    string(REPLACE "|" ";" case "${case_text}")
    list(GET case 0 want)
    list(GET case 1 flag)
    list(GET case 2 expect)
    file(REMOVE_RECURSE ${WORK_DIR}/missing/build)
    execute_process(COMMAND ${CMAKE_COMMAND} -S ${WORK_DIR}/missing -B ${WORK_DIR}/missing/build
                            -DCMAKE_PREFIX_PATH=${prefix} -DWANT=${want} ${flag}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
    string(REPLACE "\n" " " err_line "${err}")
    string(REGEX REPLACE " +" " " err_line "${err_line}")
    if(rc EQUAL 0 OR NOT err_line MATCHES "${expect}")
      message(FATAL_ERROR "find_package(parallax COMPONENTS ${want}) with ${flag}: exit ${rc}, "
                          "expected a failure naming '${expect}':\n${err}")
    endif()
  endforeach()
  message(STATUS "consumer ${MODE}: passed")
  return()
endif()
if(MODE STREQUAL "find_package")
  set(stage ${WORK_DIR}/stage)
  run(${CMAKE_COMMAND} --install ${PARALLAX_BINARY_DIR} --prefix ${stage})
  if(NOT EXISTS ${stage}/share/cmake/parallax/parallaxConfig.cmake)
    message(FATAL_ERROR "install did not write parallaxConfig.cmake under ${stage}")
  endif()
  set(extra -DCMAKE_PREFIX_PATH=${stage})
  # pkg-config: the installed parallax.pc alone must be enough to build a consumer.
  set(pc_dir ${stage}/share/pkgconfig)
  if(NOT EXISTS ${pc_dir}/parallax.pc)
    message(FATAL_ERROR "install did not write ${pc_dir}/parallax.pc")
  endif()
  find_program(PKG_CONFIG pkg-config)
  if(NOT PKG_CONFIG)
    message(FATAL_ERROR "pkg-config is not installed (Debian: pkg-config); scripts/test.sh installs it")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir}
                          ${PKG_CONFIG} --cflags parallax
                  OUTPUT_VARIABLE pc_cflags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "pkg-config --cflags parallax failed with PKG_CONFIG_PATH=${pc_dir}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir}
                          ${PKG_CONFIG} --modversion parallax
                  OUTPUT_VARIABLE pc_version OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(NOT pc_version STREQUAL EXPECTED_VERSION)
    message(FATAL_ERROR "parallax.pc says version '${pc_version}', the project ${EXPECTED_VERSION}")
  endif()
  message(STATUS "pkg-config --cflags parallax: ${pc_cflags}")
  separate_arguments(pc_flags UNIX_COMMAND "${pc_cflags}")
  file(MAKE_DIRECTORY ${WORK_DIR}/pc)
  run(${CXX_COMPILER} -std=c++17 ${pc_flags} -DEXPECTED_VERSION="${EXPECTED_VERSION}"
      ${CONSUMER_SOURCE_DIR}/../common/consumer.cpp -o ${WORK_DIR}/pc/consumer)
  run(${WORK_DIR}/pc/consumer)
else()
  set(extra -DPARALLAX_SOURCE_DIR=${PARALLAX_SOURCE_DIR})
endif()
run(${CMAKE_COMMAND} -S ${CONSUMER_SOURCE_DIR} -B ${WORK_DIR}/build
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
    -DEXPECTED_VERSION=${EXPECTED_VERSION} ${extra})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
