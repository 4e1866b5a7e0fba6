# The algorithms are a static library so that the plugin and the tests compile them once; later
# trackers of this family link the same assignment solver and MOT file reader.
add_library(percept_tracking_algorithms STATIC hungarian.cpp mot_file.cpp match_rules.cpp clear_mot.cpp)
target_link_libraries(percept_tracking_algorithms PUBLIC percept::core)
target_include_directories(percept_tracking_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Linked into a plugin built with hidden visibility: keep these symbols out of its exports too.
set_target_properties(percept_tracking_algorithms PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

percept_add_plugin(percept_tracking
  SOURCES library.cpp clear_mot_node.cpp mot_source.cpp mot_sink.cpp
  LIBRARIES percept_tracking_algorithms)
