find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET GLOBAL sndfile)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET GLOBAL alsa)

# The signal processing of the family (GCC, steered response, array geometry), without any node, so
# that the tests and bench/ call it directly. Static and position-independent, like percept_dsp.
add_library(percept_audio_dsp STATIC gcc.cpp steered_response.cpp array_geometry.cpp)
target_include_directories(percept_audio_dsp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
target_link_libraries(percept_audio_dsp PUBLIC percept::dsp PRIVATE fmt::fmt yaml-cpp)
set_target_properties(percept_audio_dsp PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

percept_add_plugin(percept_audio
  SOURCES library.cpp wav_source.cpp alsa_source.cpp pcm_capture_alsa.cpp energy_gate.cpp doa_histogram.cpp
          gcc_phat.cpp gcc_block.cpp srp_phat.cpp
  LIBRARIES PkgConfig::SNDFILE PkgConfig::ALSA percept_audio_dsp)
# The per-sample and per-bin loops run for every window; GCC 12's -O2 cost model leaves them scalar,
# and sqrt vectorizes only without errno. Neither option changes a result: every sum keeps its order.
set(PERCEPT_AUDIO_FAST $<$<NOT:$<CONFIG:Debug>>:-O3 -fno-math-errno>)
target_compile_options(percept_audio_dsp PRIVATE ${PERCEPT_AUDIO_FAST})
target_compile_options(percept_audio PRIVATE ${PERCEPT_AUDIO_FAST})
