# percept_camera: the camera model every part shares (pixels ↔ head-frame directions, ceiling pixels ↔
# floor points), with its calibration-file reader. Static and position-independent, like percept_dsp.
add_library(percept_camera STATIC src/camera_model.cpp)
add_library(percept::camera ALIAS percept_camera)
add_library(Percept::camera ALIAS percept_camera)
target_include_directories(percept_camera PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(percept_camera PUBLIC percept_core PRIVATE yaml-cpp)
# Linked into plugins built with hidden visibility: keep these symbols out of their exports too.
set_target_properties(percept_camera PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON EXPORT_NAME camera)
install(TARGETS percept_camera EXPORT PerceptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/percept/camera DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/percept)
