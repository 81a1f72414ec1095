# Two downstream projects, built and run by ctest: one takes Parallax by add_subdirectory, the
# other by find_package after a real `cmake --install` into a staging prefix.
set(consumer_work ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME consumer_add_subdirectory
         COMMAND ${CMAKE_COMMAND}
                 -DMODE=add_subdirectory
                 -DPARALLAX_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DPARALLAX_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/add_subdirectory
                 -DWORK_DIR=${consumer_work}/add_subdirectory
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DEXPECTED_VERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
add_test(NAME consumer_find_package
         COMMAND ${CMAKE_COMMAND}
                 -DMODE=find_package
                 -DPARALLAX_SOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DPARALLAX_BINARY_DIR=${PROJECT_BINARY_DIR}
                 -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/find_package
                 -DWORK_DIR=${consumer_work}/find_package
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                 -DEXPECTED_VERSION=${PROJECT_VERSION}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(consumer_add_subdirectory consumer_find_package PROPERTIES TIMEOUT 600)
# The optional components from an installation (and from the .deb where dpkg-deb is there):
# find_package(parallax REQUIRED COMPONENTS calib urdf), their dependencies found by parallax's
# config, and a missing dependency failing with the Debian package to install.
if(TARGET parallax_calib AND TARGET parallax_urdf AND PARALLAX_BUILD_APPS)
  foreach(mode components deb)
    if(mode STREQUAL "deb")
      find_program(PARALLAX_DPKG_DEB dpkg-deb)
      if(NOT PARALLAX_DPKG_DEB)
        message(STATUS "parallax: dpkg-deb not found: no .deb consumer test")
        continue()
      endif()
    endif()
    add_test(NAME consumer_${mode}
             COMMAND ${CMAKE_COMMAND}
                     -DMODE=${mode}
                     -DPARALLAX_BINARY_DIR=${PROJECT_BINARY_DIR}
                     -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/components
                     -DWORK_DIR=${consumer_work}/${mode}
                     -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                     -DCPACK_COMMAND=${CMAKE_CPACK_COMMAND}
                     -DEXPECTED_VERSION=${PROJECT_VERSION}
                     -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
    set_tests_properties(consumer_${mode} PROPERTIES TIMEOUT 600)
  endforeach()
endif()
