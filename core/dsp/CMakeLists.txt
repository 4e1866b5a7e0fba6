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
# FFTW plans measured once per build and compiled into percept_dsp, then replayed with
# FFTW_WISDOM_ONLY at run time (fft.hpp): the speed of measured plans, the determinism of FFTW_ESTIMATE.
option(PERCEPT_FFT_WISDOM "Measure FFTW plans at build time (FFTW_PATIENT) and build them into percept_dsp" ON)
set(PERCEPT_FFT_WISDOM_SIZES "64;128;256;512;1024;2048;4096;8192;16384" CACHE STRING
  "RealFft sizes whose FFTW plans the build measures; other sizes plan with FFTW_ESTIMATE")

# percept_fft_wisdom compiles fft.cpp again, without the built-in wisdom, so that it measures through
# exactly the planning code RealFft replays; its output, fft_wisdom.cpp, is a source of percept_dsp.
function(percept_dsp_fft_wisdom)
  if(NOT PERCEPT_FFT_WISDOM OR CMAKE_CROSSCOMPILING)
    message(STATUS "percept_dsp: no FFTW wisdom built in (FFTW_ESTIMATE plans)")
    return()
  endif()
  add_executable(percept_fft_wisdom tools/fft_wisdom.cpp src/fft.cpp)
  target_include_directories(percept_fft_wisdom PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(percept_fft_wisdom PRIVATE opencv_core PkgConfig::FFTW3F)
  target_compile_definitions(percept_fft_wisdom PRIVATE PERCEPT_HAVE_FFTW=1)
  if(FFTW3F_THREADS_LIBRARY)
    target_link_libraries(percept_fft_wisdom PRIVATE ${FFTW3F_THREADS_LIBRARY} Threads::Threads)
    target_compile_definitions(percept_fft_wisdom PRIVATE PERCEPT_HAVE_FFTW_THREADS=1)
  endif()
  set(wisdom_cpp ${CMAKE_CURRENT_BINARY_DIR}/fft_wisdom.cpp)
  # The same wisdom as a file, for reference and for PERCEPT_FFT_WISDOM on another installation.
  set(wisdom_txt ${CMAKE_BINARY_DIR}/share/percept/fftw3f_wisdom.txt)
  string(REPLACE ";" "," sizes "${PERCEPT_FFT_WISDOM_SIZES}")
  add_custom_command(OUTPUT ${wisdom_cpp} ${wisdom_txt}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/share/percept
    COMMAND ${CMAKE_COMMAND} -E env --unset=PERCEPT_FFT_WISDOM
            $<TARGET_FILE:percept_fft_wisdom> --sizes ${sizes} -o ${wisdom_txt} --cpp ${wisdom_cpp}
    DEPENDS percept_fft_wisdom
    COMMENT "Measuring FFTW plans for RealFft sizes ${sizes} (FFTW_PATIENT, once per build)"
    VERBATIM)
  target_sources(percept_dsp PRIVATE ${wisdom_cpp})
  target_compile_definitions(percept_dsp PRIVATE PERCEPT_HAVE_BUILTIN_FFT_WISDOM=1)
  message(STATUS "percept_dsp: FFTW wisdom measured at build time for sizes ${sizes}")
endfunction()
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
    percept_dsp_fft_wisdom()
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
