percept_test(test_tracking integration
  test_hungarian.cpp
  test_mot_file.cpp
  test_clear_mot.cpp
  test_tracking_nodes.cpp)
target_link_libraries(test_tracking PRIVATE percept_tracking_algorithms)
# Tests include the family's headers as "tracking/...".
target_include_directories(test_tracking PRIVATE ${PROJECT_SOURCE_DIR}/plugins)
add_dependencies(test_tracking percept_tracking)
