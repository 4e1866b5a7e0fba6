# percept_add_plugin(NAME SOURCES... [LIBRARIES ...] [OUTPUT_DIRECTORY dir])
# Builds one plugin family as a shared library that the registry finds at run time. The same file
# serves this tree and, installed with the SDK, out-of-tree plugins (find_package(Percept)).
include(GNUInstallDirs)

function(percept_add_plugin name)
  # The registry loads only libpercept_*.so from a plugin folder (other libraries may share it), so a
  # differently named plugin would be built and then never found.
  if(NOT name MATCHES "^percept_")
    message(FATAL_ERROR "percept_add_plugin(${name} ...): a plugin's name must start with 'percept_' "
                        "(the registry loads only libpercept_*.so from a plugin folder); call it percept_${name}")
  endif()
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Percept::core ${ARG_LIBRARIES})
  # Only the manifest entry is exported; the per-library node list stays private to the library.
  # Installed plugins sit in <prefix>/lib/percept, next to libpercept_core in <prefix>/lib.
  set_target_properties(${name} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/..")
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  else()
    # Out of tree these default to <build>/lib/percept (for PERCEPT_PLUGIN_PATH) and lib/percept.
    set(output_dir "${PERCEPT_PLUGIN_OUTPUT_DIR}")
    if(NOT output_dir)
      set(output_dir "${CMAKE_BINARY_DIR}/lib/percept")
    endif()
    set(install_dir "${PERCEPT_PLUGIN_INSTALL_DIR}")
    if(NOT install_dir)
      set(install_dir "${CMAKE_INSTALL_LIBDIR}/percept")
    endif()
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${output_dir}")
    install(TARGETS ${name} LIBRARY DESTINATION "${install_dir}")
  endif()
endfunction()
