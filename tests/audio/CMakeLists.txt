percept_test(test_audio integration
  test_audio_nodes.cpp
  test_gcc_phat.cpp
  test_srp_phat.cpp
  test_gcc_block.cpp
  test_energy_gate.cpp
  test_alsa_source.cpp
  test_bad_input.cpp
  test_pair_geometry.cpp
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

# RealFft's plans: built-in FFTW wisdom, FFTW_ESTIMATE fallback, bit-identical instances (fft.hpp).
percept_test(test_fft_wisdom unit test_fft_wisdom.cpp)
target_link_libraries(test_fft_wisdom PRIVATE percept::dsp)
add_test(NAME FftWisdomMeasure.MeasuredInAProcessOfItsOwn
  COMMAND test_fft_wisdom --gtest_also_run_disabled_tests --gtest_filter=DISABLED_FftWisdomMeasure.*)
set_tests_properties(FftWisdomMeasure.MeasuredInAProcessOfItsOwn PROPERTIES LABELS unit)
add_test(NAME FftWisdomEnv.NoneMeansEstimatePlans COMMAND test_fft_wisdom --gtest_also_run_disabled_tests --gtest_filter=DISABLED_FftWisdomEnv.*)
set_tests_properties(FftWisdomEnv.NoneMeansEstimatePlans PROPERTIES LABELS unit ENVIRONMENT PERCEPT_FFT_WISDOM=none)
add_test(NAME FftWisdomEnv.AMissingFileMeansEstimatePlans COMMAND test_fft_wisdom --gtest_also_run_disabled_tests --gtest_filter=DISABLED_FftWisdomEnv.*)
set_tests_properties(FftWisdomEnv.AMissingFileMeansEstimatePlans PROPERTIES LABELS unit
  ENVIRONMENT PERCEPT_FFT_WISDOM=${CMAKE_CURRENT_BINARY_DIR}/no/such/wisdom_none)
if(TARGET percept_fft_wisdom)
  set(wisdom_64 ${CMAKE_CURRENT_BINARY_DIR}/fft_wisdom_64.txt)
  add_test(NAME FftWisdomEnv.TheToolWritesAWisdomFile COMMAND percept_fft_wisdom --sizes 64 -o ${wisdom_64})
  set_tests_properties(FftWisdomEnv.TheToolWritesAWisdomFile PROPERTIES LABELS unit FIXTURES_SETUP fft_wisdom_64)
  add_test(NAME FftWisdomEnv.AWisdomFileIsReplayed COMMAND test_fft_wisdom --gtest_also_run_disabled_tests --gtest_filter=DISABLED_FftWisdomEnv.*)
  set_tests_properties(FftWisdomEnv.AWisdomFileIsReplayed PROPERTIES LABELS unit FIXTURES_REQUIRED fft_wisdom_64
    ENVIRONMENT PERCEPT_FFT_WISDOM=${wisdom_64})
endif()

# gcc.cpp's multiversioned loops (AVX2 where the CPU has it, else baseline x86-64) give the same bits
# as the baseline alone, and two runs give the same bits (the FFT plans are replayed, never timed).
foreach(variant multiversioned baseline)
  add_executable(gcc_digest_${variant} gcc_digest.cpp ${PROJECT_SOURCE_DIR}/plugins/audio/gcc.cpp)
  target_include_directories(gcc_digest_${variant} PRIVATE ${PROJECT_SOURCE_DIR}/plugins/audio)
  target_link_libraries(gcc_digest_${variant} PRIVATE percept::dsp fmt::fmt)
  target_compile_options(gcc_digest_${variant} PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3 -fno-math-errno>)
endforeach()
target_compile_definitions(gcc_digest_baseline PRIVATE PERCEPT_NO_SIMD_CLONES=1)
add_test(NAME GccDigest.SameBitsWithEitherInstructionSetAndInEveryRun
  COMMAND sh -c "a=$(\"$0\") && b=$(\"$1\") && c=$(\"$0\") && echo \"$a / $b / $c\" && test \"$a\" = \"$b\" && test \"$a\" = \"$c\""
          $<TARGET_FILE:gcc_digest_multiversioned> $<TARGET_FILE:gcc_digest_baseline>)
set_tests_properties(GccDigest.SameBitsWithEitherInstructionSetAndInEveryRun PROPERTIES LABELS unit)
