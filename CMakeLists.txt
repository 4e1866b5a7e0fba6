cmake_minimum_required(VERSION 3.25)
project(Percept VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(PERCEPT_WERROR "Treat warnings as errors" ON)
option(PERCEPT_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PERCEPT_BUILD_TESTS "Build the tests" ON)
option(PERCEPT_BUILD_BENCH "Build the benchmarks" ON)
option(PERCEPT_BUILD_FUZZERS "Build the libFuzzer targets (clang; scripts/fuzz.sh)" OFF)

add_compile_options(-Wall -Wextra)
# GCC 12 reports false maybe-uninitialized positives inside std::variant/std::optional copies at -O2
# (GCC bugs 105562, 107138); the warning stays on for other compilers.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-maybe-uninitialized)
endif()
if(PERCEPT_WERROR)
  add_compile_options(-Werror)
endif()
if(PERCEPT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# Host and plugins must agree on this, or plugins get STB_GNU_UNIQUE symbols (platform-facts.md).
add_compile_definitions(BOOST_DLL_USE_STD_FS)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
set(PERCEPT_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/percept)
# Build tree mirrors the install tree: bin/percept finds plugins in ../lib/percept.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(PERCEPT_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/lib/percept)
# Installed programs find libpercept_core relative to themselves, so an install tree can move
# (plugins set their own: percept_add_plugin).
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

find_package(Boost 1.74 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc)
find_package(Threads REQUIRED)

include(cmake/PerceptPlugin.cmake)

add_subdirectory(core)
add_subdirectory(plugins)
add_subdirectory(apps)
add_subdirectory(examples/level_flag)
if(PERCEPT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PERCEPT_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PERCEPT_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
include(cmake/PerceptInstall.cmake)
