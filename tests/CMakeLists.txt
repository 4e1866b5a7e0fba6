find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

# Small plugins that exercise the registry and the executor; built outside the plugin folder so
# that `percept plugins` never lists them.
set(TEST_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins/good)
set(BROKEN_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins/broken)
percept_add_plugin(percept_testnodes SOURCES plugins/test_nodes.cpp OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR})
percept_add_plugin(percept_bad_abi SOURCES plugins/bad_abi.cpp OUTPUT_DIRECTORY ${BROKEN_PLUGIN_DIR})
percept_add_plugin(percept_duplicate SOURCES plugins/duplicate.cpp OUTPUT_DIRECTORY ${BROKEN_PLUGIN_DIR})
add_library(percept_no_entry MODULE plugins/no_entry.cpp)
set_target_properties(percept_no_entry PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${BROKEN_PLUGIN_DIR})

# percept_test(NAME LABEL SOURCES...): one GoogleTest executable, every test labelled.
set(PERCEPT_TESTS_DIR ${CMAKE_CURRENT_SOURCE_DIR})
function(percept_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE percept::core opencv_imgproc GTest::gtest_main GTest::gmock yaml-cpp)
  target_include_directories(${name} PRIVATE ${PERCEPT_TESTS_DIR})
  target_compile_definitions(${name} PRIVATE
    PERCEPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    PERCEPT_TEST_DATA_DIR="${PERCEPT_TESTS_DIR}"
    PERCEPT_TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}"
    PERCEPT_BROKEN_PLUGIN_DIR="${BROKEN_PLUGIN_DIR}"
    PERCEPT_PLUGIN_DIR="${PERCEPT_PLUGIN_OUTPUT_DIR}"
    PERCEPT_CLI="$<TARGET_FILE:percept>")
  add_dependencies(${name} percept percept_io percept_testnodes percept_bad_abi percept_duplicate percept_no_entry)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 30)
endfunction()

percept_test(test_sdk unit
  unit/test_output_file.cpp
  unit/test_parameters.cpp
  unit/test_messages.cpp
  unit/test_sync_policies.cpp)
percept_test(test_camera_model unit
  unit/test_camera_model.cpp)
# OpenCV's own projection is the reference for both lens models.
target_link_libraries(test_camera_model PRIVATE percept::camera opencv_calib3d)
percept_test(test_pipelines unit
  unit/test_validation_errors.cpp
  unit/test_variants.cpp)
percept_test(test_runtime integration
  integration/test_registry.cpp
  integration/test_executor.cpp
  integration/test_io_nodes.cpp
  integration/test_live_execution.cpp)
percept_test(test_cli integration
  integration/test_cli.cpp)
# Both check every shipped pipeline and variant, whose nodes come from every plugin family.
foreach(t test_pipelines test_cli)
  add_dependencies(${t} percept_sim percept_audio percept_vision percept_fusion percept_tracking percept_actuators)
endforeach()
# The shipped pipelines on simulated scenes, with 1 and 3 threads: about a minute.
percept_test(test_pipeline_determinism determinism
  integration/test_pipeline_determinism.cpp)
add_dependencies(test_pipeline_determinism percept_sim percept_audio percept_vision percept_fusion percept_tracking)

# One folder of tests per plugin family, using percept_test() above.
foreach(family tracking sim audio recording vision fusion actuators)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()

# docs/nodes.md is generated from the nodes' declarations: it must match what the build declares.
add_test(NAME Docs.NodeReferenceMatchesTheDeclarations
  COMMAND sh -c "\"$<TARGET_FILE:percept>\" docs | diff -u \"${PROJECT_SOURCE_DIR}/docs/nodes.md\" - || { echo 'docs/nodes.md is stale: run build/bin/percept docs > docs/nodes.md'; exit 1; }")
set_tests_properties(Docs.NodeReferenceMatchesTheDeclarations PROPERTIES LABELS unit ENVIRONMENT "PERCEPT_PLUGIN_PATH=")

# docs/plugin-guide.md shows examples/level_flag/level_flag.cpp, which the tree builds and tests: the
# page must show the file as it is (the first cpp block of the page).
add_test(NAME Docs.PluginGuideShowsTheExampleAsBuilt
  COMMAND sh -c "sed -n '/^```cpp/,/^```/{/^```/d;p;}' \"${PROJECT_SOURCE_DIR}/docs/plugin-guide.md\" | sed -n '1,/^PERCEPT_PLUGIN_LIBRARY/p' | diff -u \"${PROJECT_SOURCE_DIR}/examples/level_flag/level_flag.cpp\" - || { echo 'docs/plugin-guide.md section 1 differs from examples/level_flag/level_flag.cpp'; exit 1; }")
set_tests_properties(Docs.PluginGuideShowsTheExampleAsBuilt PROPERTIES LABELS unit)
