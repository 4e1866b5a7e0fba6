# percept_dsp: signal-processing building blocks shared by the simulator and the audio plugins (the
# FFT, FFT convolution). Static and position-independent, so plugins link their own copy.
add_library(percept_dsp STATIC
  src/convolution.cpp
  src/fft.cpp)
add_library(percept::dsp ALIAS percept_dsp)
add_library(Percept::dsp ALIAS percept_dsp)
target_include_directories(percept_dsp PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(percept_dsp PRIVATE opencv_core)
set_target_properties(percept_dsp PROPERTIES POSITION_INDEPENDENT_CODE ON)

# FFTW3f is GPL: a binary linked with it is distributed under the GPL. OFF keeps every binary under
# permissive licences, with OpenCV's DFT doing the transforms (about 5-7× slower, platform-facts.md).
option(PERCEPT_USE_FFTW "Use FFTW3f (GPL) for FFTs when found; OFF uses OpenCV's DFT (Apache-2.0)" ON)
set(PERCEPT_FFT_BACKEND "opencv")
if(PERCEPT_USE_FFTW)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(FFTW3F QUIET IMPORTED_TARGET fftw3f)
  endif()
  if(FFTW3F_FOUND)
    # fftw3f_threads makes FFTW's planner lock itself, which the per-copy mutex in fft.cpp cannot do
    # across plugins; it goes first on the link line because it calls into fftw3f.
    find_library(FFTW3F_THREADS_LIBRARY fftw3f_threads HINTS ${FFTW3F_LIBRARY_DIRS})
    if(FFTW3F_THREADS_LIBRARY)
      target_link_libraries(percept_dsp PRIVATE ${FFTW3F_THREADS_LIBRARY} Threads::Threads)
      target_compile_definitions(percept_dsp PRIVATE PERCEPT_HAVE_FFTW_THREADS=1)
    endif()
    target_link_libraries(percept_dsp PRIVATE PkgConfig::FFTW3F)
    target_compile_definitions(percept_dsp PRIVATE PERCEPT_HAVE_FFTW=1)
    set(PERCEPT_FFT_BACKEND "fftw3f ${FFTW3F_VERSION}")
  else()
    message(STATUS "percept_dsp: PERCEPT_USE_FFTW is ON but pkg-config found no fftw3f; using OpenCV's DFT")
  endif()
endif()
message(STATUS "percept_dsp: FFT backend ${PERCEPT_FFT_BACKEND}")
# Installed with the SDK (cmake/PerceptInstall.cmake) for out-of-tree plugins; PerceptConfig.cmake
# recreates the FFTW target this static library links.
set_target_properties(percept_dsp PROPERTIES EXPORT_NAME dsp)
install(TARGETS percept_dsp EXPORT PerceptTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/percept/dsp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/percept)
set(PERCEPT_DSP_USES_FFTW OFF CACHE INTERNAL "percept_dsp links PkgConfig::FFTW3F" FORCE)
if(FFTW3F_FOUND)
  set_property(CACHE PERCEPT_DSP_USES_FFTW PROPERTY VALUE ON)
endif()
