find_package(CLI11 REQUIRED)
add_executable(percept main.cpp prepare.cpp listing.cpp run.cpp recording.cpp)
target_link_libraries(percept PRIVATE percept::core CLI11::CLI11)
add_custom_target(percept_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/revision.cpp
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteRevision.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp
  COMMENT "code revision")
target_sources(percept PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/revision.cpp)
target_include_directories(percept PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(percept percept_revision)
# `percept simulate`: the scene simulator (plugins/sim/scene) and where its data set finds the shared data.
target_sources(percept PRIVATE simulate.cpp)
target_link_libraries(percept PRIVATE percept_scene)
target_compile_definitions(percept PRIVATE PERCEPT_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
# `percept train`, `eval` and `compare`: the fusion family's evaluation (plugins/fusion) and its reports.
target_sources(percept PRIVATE train.cpp eval.cpp eval_metrics.cpp eval_faces.cpp csv_cells.cpp eval_report.cpp eval_plots.cpp compare.cpp compare_bootstrap.cpp compare_tracks.cpp)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
target_link_libraries(percept PRIVATE percept_fusion_math opencv_imgproc opencv_imgcodecs)
install(TARGETS percept RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
