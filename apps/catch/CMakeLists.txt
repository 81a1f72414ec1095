# The catch Monte Carlo's runs (catch_runs.cpp), linked by parallax_catch and its tests. Not
# installed; not part of the library.
find_package(Threads REQUIRED)
add_library(parallax_catch_runs STATIC catch_runs.cpp catch_ca.cpp catch_imm.cpp
            catch_imm_turn.cpp)
target_include_directories(parallax_catch_runs PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(parallax_catch_runs PUBLIC parallax_thesis Threads::Threads
                      PRIVATE parallax_warnings)
# Position-independent where the Python module links it (python/: parallax.catch_run).
if(PARALLAX_THESIS_PIC)
  set_target_properties(parallax_catch_runs PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
