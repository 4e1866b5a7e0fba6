# percept_scene: the scene simulator's model, scene-file parser and renderer to recording folders.
# Static, linked by the percept_sim plugin (sim_microphones, truth_source) and by `percept simulate`.
find_package(PkgConfig REQUIRED)
pkg_check_modules(SIM_SNDFILE REQUIRED IMPORTED_TARGET sndfile)
add_library(percept_scene STATIC
  audio_dataset.cpp
  audio_file.cpp
  diffuse_noise.cpp
  espeak.cpp
  recording.cpp
  resample.cpp
  scene.cpp
  scene_parser.cpp
  simulation.cpp
  truth.cpp
  truth_csv.cpp
  voices.cpp)
# Headers are included as "scene/scene.hpp" (the include folder of percept_acoustics).
target_link_libraries(percept_scene PUBLIC percept_acoustics percept::core yaml-cpp PRIVATE PkgConfig::SIM_SNDFILE fmt::fmt)
# Linked into a plugin built with hidden visibility: keep these symbols out of its exports too.
set_target_properties(percept_scene PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
