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
