# The thesis application: the thesis's scenes, runs and prediction experiment,
# compiled once here and linked by parallax_demo, parallax_stream, parallax_predictors, the
# tests and bench_servo. Not installed; not part of the library. One unit per predictor so
# that the build runs them in parallel and none instantiates every servo.
add_library(parallax_thesis STATIC
  experiments.cpp experiments_kf.cpp experiments_rls.cpp experiments_ekf.cpp
  experiments_ukf.cpp prediction_experiment.cpp pixels.cpp)
target_include_directories(parallax_thesis PUBLIC ${PROJECT_SOURCE_DIR}/apps)
target_link_libraries(parallax_thesis PUBLIC parallax::parallax PRIVATE parallax_warnings)
