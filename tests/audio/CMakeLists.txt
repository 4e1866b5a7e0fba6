percept_test(test_audio integration
  test_audio_nodes.cpp
  test_gcc_phat.cpp
  test_srp_phat.cpp
  test_gcc_block.cpp
  test_energy_gate.cpp
  test_alsa_source.cpp
  test_bad_input.cpp
  test_audio_doa_pipeline.cpp
  # alsa_source is built in as well, to drive it through a scripted PcmCapture.
  ${PROJECT_SOURCE_DIR}/plugins/audio/alsa_source.cpp
  ${PROJECT_SOURCE_DIR}/plugins/audio/pcm_capture_alsa.cpp)
target_link_libraries(test_audio PRIVATE PkgConfig::SNDFILE PkgConfig::ALSA percept::dsp percept_audio_dsp)
add_dependencies(test_audio percept_audio)

# The reverberant accuracy floor over simulated recordings (issue: T60 0.2 s / 20 dB bin accuracy ≥ 0.9;
# PHAT beats plain cross-correlation where reverberant and SNR ≥ 10 dB). The full table is
# `scripts/doa_accuracy.py DATASET --markdown docs/results.md` (docs/results.md says how it was made).
add_test(NAME DoaAccuracy.QuickDatasetsMeetTheFloor
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/doa_accuracy_floor.sh $<TARGET_FILE:percept> ${CMAKE_CURRENT_BINARY_DIR}/doa_accuracy)
set_tests_properties(DoaAccuracy.QuickDatasetsMeetTheFloor PROPERTIES LABELS accuracy TIMEOUT 600 SKIP_RETURN_CODE 77)
