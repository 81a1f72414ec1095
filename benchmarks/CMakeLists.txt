find_package(benchmark REQUIRED)

function(parallax_add_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE parallax::parallax parallax_warnings benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # ctest runs each benchmark once, briefly, only to see that it works: never a timed test.
  add_test(NAME ${name}_smoke COMMAND ${name} --benchmark_min_time=0.001)
endfunction()

parallax_add_benchmark(bench_geometry)
parallax_add_benchmark(bench_predict)
parallax_add_benchmark(bench_servo)
