# The SDK as a CMake package, twice: `cmake --install` puts the CLI, libpercept_core, the public
# headers, the plugins and the package into the prefix, and the build folder itself is a package too
# (-DCMAKE_PREFIX_PATH=build), so out-of-tree plugins build with find_package(Percept) either way.
include(CMakePackageConfigHelpers)
set(PERCEPT_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Percept)
# Before 1.0 a minor version may change the plugin ABI (PERCEPT_ABI_VERSION); patch versions do not.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/PerceptConfigVersion.cmake COMPATIBILITY SameMinorVersion)
configure_file(cmake/PerceptDependencies.cmake.in ${CMAKE_BINARY_DIR}/PerceptDependencies.cmake @ONLY)

# The build tree's package: its root holds PerceptConfig.cmake, the version file and the targets.
export(EXPORT PerceptTargets NAMESPACE Percept:: FILE ${CMAKE_BINARY_DIR}/PerceptTargets.cmake)
configure_file(cmake/PerceptBuildTreeConfig.cmake.in ${CMAKE_BINARY_DIR}/PerceptConfig.cmake @ONLY)

# The installed package, relocatable.
install(EXPORT PerceptTargets NAMESPACE Percept:: DESTINATION ${PERCEPT_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/PerceptConfig.cmake.in ${CMAKE_BINARY_DIR}/install/PerceptConfig.cmake
  INSTALL_DESTINATION ${PERCEPT_CMAKE_INSTALL_DIR}
  PATH_VARS CMAKE_INSTALL_BINDIR PERCEPT_PLUGIN_INSTALL_DIR)
install(FILES
  ${CMAKE_BINARY_DIR}/install/PerceptConfig.cmake
  ${CMAKE_BINARY_DIR}/PerceptConfigVersion.cmake
  ${CMAKE_BINARY_DIR}/PerceptDependencies.cmake
  cmake/PerceptPlugin.cmake
  DESTINATION ${PERCEPT_CMAKE_INSTALL_DIR})
