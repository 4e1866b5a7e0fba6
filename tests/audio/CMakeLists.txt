percept_test(test_audio integration test_audio_nodes.cpp test_gcc_phat.cpp)
target_link_libraries(test_audio PRIVATE PkgConfig::SNDFILE percept::dsp)
add_dependencies(test_audio percept_audio)
