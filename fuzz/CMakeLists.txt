# libFuzzer targets for every decoder. Clang only: configure with
#   CC=clang CXX=clang++ cmake -S . -B build/fuzz -DPARALLAX_BUILD_FUZZERS=ON
# They are built with -fsanitize=fuzzer,address,undefined; run one with e.g.
#   build/fuzz/fuzz/fuzz_bcap -max_total_time=30 fuzz/corpus/bcap
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "parallax: PARALLAX_BUILD_FUZZERS needs clang (libFuzzer); use CXX=clang++")
endif()
foreach(name fuzz_raw_doubles fuzz_framed fuzz_bcap)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE parallax::parallax)
  target_compile_options(${name} PRIVATE -g -O1 -fsanitize=fuzzer,address,undefined
                         -fno-sanitize-recover=undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
# Seeds: one valid packet of each kind, written by a small generator at build time.
add_executable(fuzz_seeds make_seeds.cpp)
target_link_libraries(fuzz_seeds PRIVATE parallax::parallax)
