# percept_scene: the scene simulator's model, scene-file parser and renderer to recording folders.
# Static, linked by the percept_sim plugin (sim_microphones, truth_source, sim_head_camera) and by
# `percept simulate`.
find_package(PkgConfig REQUIRED)
# The head camera reads photographs and writes MJPG video.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
pkg_check_modules(SIM_SNDFILE REQUIRED IMPORTED_TARGET sndfile)
add_library(percept_scene STATIC
  audio_dataset.cpp
  dataset_runner.cpp
  audio_file.cpp
  ceiling_camera.cpp
  ceiling_video.cpp
  diffuse_noise.cpp
  espeak.cpp
  head_camera.cpp
  head_video.cpp
  image_library.cpp
  ksera_dataset.cpp
  lighting.cpp
  person_motion.cpp
  recording.cpp
  resample.cpp
  robot_motion.cpp
  scene.cpp
  scene_parser.cpp
  simulation.cpp
  speaker_dataset.cpp
  truth.cpp
  truth_csv.cpp
  voices.cpp)
# Headers are included as "scene/scene.hpp" (the include folder of percept_acoustics).
target_link_libraries(percept_scene PUBLIC percept_acoustics percept::core percept::camera yaml-cpp opencv_core
  PRIVATE PkgConfig::SIM_SNDFILE fmt::fmt opencv_imgproc opencv_imgcodecs opencv_videoio)
# Where the face photographs are (../shared/data/faces); $PERCEPT_DATA_DIR overrides it at run time.
target_compile_definitions(percept_scene PRIVATE PERCEPT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# Linked into a plugin built with hidden visibility: keep these symbols out of its exports too.
set_target_properties(percept_scene PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
