# percept_core: the plugin SDK (public headers) and the runtime (registry, pipelines, executor).
add_library(percept_core SHARED
  src/basics.cpp
  src/diagnostics.cpp
  src/executor.cpp
  src/graph.cpp
  src/harness.cpp
  src/output_file.cpp
  src/parameter.cpp
  src/pipeline.cpp
  src/registry.cpp
  src/sync_policy.cpp
)
add_library(percept::core ALIAS percept_core)
target_include_directories(percept_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(percept_core
  PUBLIC opencv_core fmt::fmt Boost::headers Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE yaml-cpp)
target_compile_definitions(percept_core PRIVATE
  PERCEPT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${PERCEPT_PLUGIN_INSTALL_DIR}")
set_target_properties(percept_core PROPERTIES OUTPUT_NAME percept_core VERSION ${PROJECT_VERSION})
install(TARGETS percept_core LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/percept DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(dsp)
