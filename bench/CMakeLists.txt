find_package(benchmark REQUIRED)

if(TARGET percept_acoustics)
  add_executable(bench_acoustics bench_acoustics.cpp)
  target_link_libraries(bench_acoustics PRIVATE percept_acoustics benchmark::benchmark)
endif()

add_executable(bench_executor bench_executor.cpp)
target_link_libraries(bench_executor PRIVATE percept::core benchmark::benchmark)
target_compile_definitions(bench_executor PRIVATE PERCEPT_PLUGIN_DIR="${PERCEPT_PLUGIN_OUTPUT_DIR}")
add_dependencies(bench_executor percept_io)

# GCC-PHAT windows per second and the audio branch's real-time factor (bench/run_gcc_bench.sh).
if(TARGET percept_audio_dsp)
  add_executable(bench_gcc bench_gcc.cpp)
  target_link_libraries(bench_gcc PRIVATE percept_audio_dsp percept::core PkgConfig::SNDFILE benchmark::benchmark)
  target_compile_definitions(bench_gcc PRIVATE PERCEPT_PLUGIN_DIR="${PERCEPT_PLUGIN_OUTPUT_DIR}")
  add_dependencies(bench_gcc percept_audio)
endif()

# The issue's measurement for whole scenes (parse, render, write a recording folder).
if(TARGET percept_scene)
  add_executable(bench_scene bench_scene.cpp)
  target_link_libraries(bench_scene PRIVATE percept_scene benchmark::benchmark)
  target_compile_definitions(bench_scene PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

# The vision branches' frames per second (proto-objects, face detector, decoding) in one run.
if(TARGET percept_vision_core)
  add_executable(bench_vision bench_vision.cpp)
  target_link_libraries(bench_vision PRIVATE percept_vision_core opencv_videoio opencv_imgcodecs benchmark::benchmark)
  target_compile_definitions(bench_vision PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PERCEPT_PLUGIN_DIR="${PERCEPT_PLUGIN_OUTPUT_DIR}")
  add_dependencies(bench_vision percept_vision)
endif()

# KSERA localization frames per second: the shipped pipeline on synthetic ceiling recordings (issue 10).
if(TARGET percept_tracking)
  add_executable(bench_ksera bench_ksera.cpp)
  target_link_libraries(bench_ksera PRIVATE percept::core percept::camera opencv_imgproc opencv_videoio benchmark::benchmark)
  target_include_directories(bench_ksera PRIVATE ${PROJECT_SOURCE_DIR}/tests/tracking)
  target_compile_definitions(bench_ksera PRIVATE PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PERCEPT_PLUGIN_DIR="${PERCEPT_PLUGIN_OUTPUT_DIR}")
  add_dependencies(bench_ksera percept_tracking percept_vision percept_io)
endif()
