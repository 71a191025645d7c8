# libFuzzer targets (PNEUMO_FUZZ=ON, clang): every library of the build is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top CMakeLists.txt); these link libFuzzer's main.
#
#   CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DPNEUMO_FUZZ=ON \
#     -DPNEUMO_BUILD_TESTS=OFF -DPNEUMO_BUILD_BENCHMARKS=OFF
#   cmake --build build-fuzz --target pneumo_fuzz
#   build-fuzz/fuzz/log_reader_fuzz fuzz/corpus/log_reader_fuzz   (or scripts/fuzz.sh)
#
# The seed corpus of each target is fuzz/corpus/<target>/.
add_custom_target(pneumo_fuzz)
function(pneumo_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(pneumo_fuzz ${name})
endfunction()

pneumo_add_fuzzer(log_reader_fuzz pneumo::model)
pneumo_add_fuzzer(flow_reader_fuzz pneumo::model)
pneumo_add_fuzzer(json_readers_fuzz pneumo::model)
# The spec reader and only what it needs of validate: the whole library (and rig under it) would
# double the phase's build time.
target_sources(json_readers_fuzz PRIVATE
  ${PROJECT_SOURCE_DIR}/validate/src/spec.cpp
  ${PROJECT_SOURCE_DIR}/validate/src/metric_table.cpp
  ${PROJECT_SOURCE_DIR}/validate/src/clopper_pearson.cpp)
target_include_directories(json_readers_fuzz PRIVATE
  ${PROJECT_SOURCE_DIR}/validate/include ${PROJECT_SOURCE_DIR}/rig/include)
pneumo_add_fuzzer(bench_datagram_fuzz pneumo::model)
