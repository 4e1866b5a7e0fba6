find_package(benchmark REQUIRED)

if(TARGET percept_acoustics)
  add_executable(bench_acoustics bench_acoustics.cpp)
  target_link_libraries(bench_acoustics PRIVATE percept_acoustics benchmark::benchmark)
endif()
