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
  src/recording.cpp
  src/registry.cpp
  src/serialization.cpp
  src/standard_serializers.cpp
  src/sync_policy.cpp
  src/text_quoting.cpp
  src/yaml_reader.cpp
)
add_library(percept::core ALIAS percept_core)
add_library(Percept::core ALIAS percept_core)  # the name the installed package exports
target_include_directories(percept_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(percept_core
  PUBLIC opencv_core fmt::fmt Boost::headers Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE yaml-cpp)
target_compile_definitions(percept_core PRIVATE
  PERCEPT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${PERCEPT_PLUGIN_INSTALL_DIR}")
# Plugins built against the installed SDK need both: the headers are C++20, and a plugin built without
# BOOST_DLL_USE_STD_FS gets STB_GNU_UNIQUE symbols (platform-facts.md).
target_compile_features(percept_core PUBLIC cxx_std_20)
target_compile_definitions(percept_core PUBLIC BOOST_DLL_USE_STD_FS)
set_target_properties(percept_core PROPERTIES OUTPUT_NAME percept_core VERSION ${PROJECT_VERSION} EXPORT_NAME core)
install(TARGETS percept_core EXPORT PerceptTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/percept DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
add_subdirectory(dsp)
add_subdirectory(camera)
