# A plugin built outside the Percept tree, against an installed SDK:
#   cmake -S examples/out_of_tree -B build-loudness -DCMAKE_PREFIX_PATH=<Percept prefix>
#   cmake --build build-loudness
#   PERCEPT_PLUGIN_PATH=build-loudness/lib/percept <prefix>/bin/percept inspect loudness
#   (configure with -DLOUDNESS_BUILD_TESTS=ON for the plugin's NodeHarness test, then
#   ctest --test-dir build-loudness; it needs GoogleTest)
cmake_minimum_required(VERSION 3.25)
project(percept_loudness VERSION 1.0.0 LANGUAGES CXX)

find_package(Percept 0.1 REQUIRED)

percept_add_plugin(percept_loudness SOURCES loudness.cpp)

# The plugin's own test: NodeHarness (percept/harness.hpp, in Percept::core) runs the node through
# the real executor; the test finds the plugin through PERCEPT_PLUGIN_PATH.
option(LOUDNESS_BUILD_TESTS "build the plugin's NodeHarness test (needs GoogleTest)" OFF)
if(LOUDNESS_BUILD_TESTS)
  find_package(GTest 1.12 REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_executable(test_loudness test_loudness.cpp)
  target_link_libraries(test_loudness PRIVATE Percept::core GTest::gtest_main)
  target_compile_definitions(test_loudness PRIVATE LOUDNESS_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/lib/percept")
  add_dependencies(test_loudness percept_loudness)
  gtest_discover_tests(test_loudness)
endif()
