# The vision family's tests: the nodes through the harness with the real plugin (integration), and the
# measurements on real photographs (accuracy).
percept_test(test_vision integration
  test_video_sources.cpp
  test_proto_objects.cpp
  test_visual_histogram.cpp
  test_overlay_writer.cpp
  test_bad_input.cpp)
percept_test(test_vision_accuracy accuracy
  test_vision_accuracy.cpp)
foreach(t test_vision test_vision_accuracy)
  target_link_libraries(${t} PRIVATE percept_vision_core opencv_videoio opencv_imgcodecs opencv_objdetect)
  add_dependencies(${t} percept_vision)
endforeach()
