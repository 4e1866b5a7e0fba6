find_package(benchmark REQUIRED)

if(TARGET percept_acoustics)
  add_executable(bench_acoustics bench_acoustics.cpp)
  target_link_libraries(bench_acoustics PRIVATE percept_acoustics benchmark::benchmark)
endif()

add_executable(bench_executor bench_executor.cpp)
target_link_libraries(bench_executor PRIVATE percept::core benchmark::benchmark)
target_compile_definitions(bench_executor PRIVATE PERCEPT_PLUGIN_DIR="${PERCEPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_executor percept_io)
