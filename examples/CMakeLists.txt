function(parallax_add_example target source)
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE parallax::parallax parallax_warnings)
endfunction()

parallax_add_example(parallax_geometry 01_stereo_geometry.cpp)
parallax_add_example(parallax_predictors 02_predictors.cpp)
