percept_test(test_tracking integration
  test_hungarian.cpp
  test_mot_file.cpp
  test_clear_mot.cpp
  test_tracking_nodes.cpp)
target_link_libraries(test_tracking PRIVATE percept_tracking_algorithms)
# Tests include the family's headers as "tracking/...".
target_include_directories(test_tracking PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(test_tracking percept_tracking)

# KSERA localization: the filter, the cues and Sigma-Pi (unit), then the shipped pipeline on a
# synthetic recording (integration; it reads video through percept_vision's video_source).
percept_test(test_ksera_units unit
  test_particle_filter.cpp
  test_sigma_pi.cpp
  test_cues.cpp
  test_foot_point.cpp
  test_template_cue.cpp)
target_link_libraries(test_ksera_units PRIVATE percept_tracking_algorithms opencv_videoio opencv_imgcodecs)
target_include_directories(test_ksera_units PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(test_ksera_units percept_tracking)
percept_test(test_ksera_localization integration
  test_ksera_localization.cpp)
target_link_libraries(test_ksera_localization PRIVATE percept_tracking_algorithms opencv_videoio)
target_include_directories(test_ksera_localization PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(test_ksera_localization percept_tracking percept_vision)

# `percept compare` on tracking runs: the Table 1 pooling (apps/percept/compare_tracks.hpp).
percept_test(test_compare_tracks unit
  test_compare_tracks.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/compare_tracks.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/csv_cells.cpp
  ${PROJECT_SOURCE_DIR}/apps/percept/compare_bootstrap.cpp)
target_include_directories(test_compare_tracks PRIVATE ${PROJECT_SOURCE_DIR}/apps/percept)

# The shipped pipeline on the simulator's seated scene (percept simulate, then percept run twice):
# tens of seconds.
percept_test(test_ksera_seated accuracy
  test_ksera_seated.cpp)
target_link_libraries(test_ksera_seated PRIVATE percept_tracking_algorithms)
target_include_directories(test_ksera_seated PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(test_ksera_seated percept_tracking percept_vision percept_sim)
