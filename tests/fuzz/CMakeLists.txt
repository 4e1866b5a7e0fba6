# libFuzzer targets (clang): scripts/fuzz.sh configures build-fuzz/ with PERCEPT_BUILD_FUZZERS=ON,
# AddressSanitizer + UBSan and -fsanitize=fuzzer-no-link everywhere, and runs each target for a bounded
# time on the seed corpus in corpus/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "PERCEPT_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

# The loader target builds graphs against real contracts: the io nodes and the test nodes (back-edges,
# initial values, optional inputs), the latter built here under a name of its own.
set(FUZZ_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
percept_add_plugin(percept_fuzznodes SOURCES ${PROJECT_SOURCE_DIR}/tests/plugins/test_nodes.cpp OUTPUT_DIRECTORY ${FUZZ_PLUGIN_DIR})

function(percept_fuzzer name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE percept::core)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

percept_fuzzer(fuzz_pipeline_loader fuzz_pipeline_loader.cpp)
target_compile_definitions(fuzz_pipeline_loader PRIVATE PERCEPT_FUZZ_PLUGIN_DIRS="${PERCEPT_PLUGIN_OUTPUT_DIR}/libpercept_io.so:${FUZZ_PLUGIN_DIR}")
add_dependencies(fuzz_pipeline_loader percept_io percept_fuzznodes)

percept_fuzzer(fuzz_recording_reader fuzz_recording_reader.cpp)
