# The algorithms are a static library so that the plugin and the tests compile them once; later
# trackers of this family link the same assignment solver and MOT file reader. The KSERA localization
# (particle filters, the four cues, Sigma-Pi) is here too, so that tests and bench/ call it directly.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d ml objdetect video)
add_library(percept_tracking_algorithms STATIC hungarian.cpp mot_file.cpp match_rules.cpp clear_mot.cpp
  particle_filter.cpp color_histogram.cpp keypoint_memory.cpp shape_network.cpp sigma_pi.cpp sudden_changes.cpp
  top_view_template.cpp)
target_link_libraries(percept_tracking_algorithms PUBLIC percept::core percept::camera opencv_imgproc opencv_features2d opencv_ml opencv_objdetect opencv_video)
target_include_directories(percept_tracking_algorithms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Linked into a plugin built with hidden visibility: keep these symbols out of its exports too.
set_target_properties(percept_tracking_algorithms PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

percept_add_plugin(percept_tracking
  SOURCES library.cpp clear_mot_node.cpp mot_source.cpp mot_sink.cpp
          pf_predict.cpp pf_update.cpp color_memory.cpp shape_memory.cpp motion_cue.cpp shape_nn.cpp shape_nn_trainer.cpp
          sigma_pi_node.cpp base_velocity_source.cpp foot_point.cpp template_cue.cpp
  LIBRARIES percept_tracking_algorithms opencv_imgcodecs)
