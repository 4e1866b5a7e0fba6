# The installable SDK: `cmake --install` puts the CLI, libpercept_core, the public headers, the
# plugins and this CMake package into the prefix, so find_package(Percept) builds out-of-tree plugins.
include(CMakePackageConfigHelpers)
set(PERCEPT_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/Percept)

install(EXPORT PerceptTargets NAMESPACE Percept:: DESTINATION ${PERCEPT_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/PerceptConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/PerceptConfig.cmake
  INSTALL_DESTINATION ${PERCEPT_CMAKE_INSTALL_DIR}
  PATH_VARS CMAKE_INSTALL_BINDIR PERCEPT_PLUGIN_INSTALL_DIR)
# Before 1.0 a minor version may change the plugin ABI (PERCEPT_ABI_VERSION); patch versions do not.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/PerceptConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/PerceptConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/PerceptConfigVersion.cmake
  cmake/PerceptPlugin.cmake
  DESTINATION ${PERCEPT_CMAKE_INSTALL_DIR})
