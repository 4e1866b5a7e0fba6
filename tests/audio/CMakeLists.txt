percept_test(test_audio integration test_audio_nodes.cpp)
target_link_libraries(test_audio PRIVATE PkgConfig::SNDFILE)
add_dependencies(test_audio percept_audio)
