# The thesis application: the thesis's scenes, runs and prediction experiment,
# compiled once here and linked by parallax_demo, parallax_stream, parallax_predictors, the
# tests and bench_servo. Not installed; not part of the library. One unit per predictor type
# (experiments_<name>.cpp: thesis/predictors.hpp) so that the build runs them in parallel and
# none instantiates every servo; a new predictor's unit is picked up here as it is.
file(GLOB parallax_thesis_predictor_units CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/experiments_*.cpp)
add_library(parallax_thesis STATIC experiments.cpp ${parallax_thesis_predictor_units} pixels.cpp)
target_include_directories(parallax_thesis PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(parallax_thesis PUBLIC parallax::parallax PRIVATE parallax_warnings)
# Position-independent where the Python module links it (python/: parallax.catch_run).
if(PARALLAX_THESIS_PIC)
  set_target_properties(parallax_thesis PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
