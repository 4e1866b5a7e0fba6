find_package(PkgConfig REQUIRED)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET GLOBAL sndfile)
percept_add_plugin(percept_audio
  SOURCES library.cpp wav_source.cpp energy_gate.cpp doa_histogram.cpp gcc.cpp gcc_phat.cpp
  LIBRARIES PkgConfig::SNDFILE percept::dsp)
