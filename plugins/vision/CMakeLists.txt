# The image processing of the family (skin model, saliency and proto-objects, face detection, angle
# histograms through the camera model, overlay drawing), without any node, so that the tests and
# bench/ call it directly. Static and position-independent, like percept_audio_dsp.
add_library(percept_vision_core STATIC skin_model.cpp saliency.cpp face_detection.cpp azimuth_histogram.cpp overlay_drawing.cpp)
target_include_directories(percept_vision_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(percept_vision_core PUBLIC percept::core percept::camera opencv_imgproc opencv_objdetect PRIVATE fmt::fmt)
set_target_properties(percept_vision_core PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

percept_add_plugin(percept_vision
  SOURCES library.cpp video_source.cpp image_sequence_source.cpp proto_objects.cpp visual_histogram.cpp
          face_detector.cpp detections_to_histogram.cpp overlay_writer.cpp
  LIBRARIES percept_vision_core opencv_videoio opencv_imgcodecs)
