# Configures, builds and runs one consumer project; fails on the first step that fails.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "consumer step failed (${rc}): ${ARGN}")
  endif()
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(extra "")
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
