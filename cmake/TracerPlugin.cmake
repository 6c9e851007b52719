# tracer_add_plugin(NAME name SOURCES a.cc b.cc [LIBS lib...])
# Builds one plugin as a MODULE library into the build's plugin folder.
# The same function is installed with the tracer CMake package for
# out-of-tree plugins (find_package(tracer) then tracer_add_plugin(...)).
function(tracer_add_plugin)
  cmake_parse_arguments(P "" "NAME" "SOURCES;LIBS" ${ARGN})
  if(NOT P_NAME)
    message(FATAL_ERROR "tracer_add_plugin: NAME is required")
  endif()
  set(target tracer_plugin_${P_NAME})
  add_library(${target} MODULE ${P_SOURCES})
  if(TARGET tracer::core)
    target_link_libraries(${target} PRIVATE tracer::core ${P_LIBS})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    OUTPUT_NAME "tracer_${P_NAME}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(DEFINED TRACER_PLUGIN_OUTPUT_DIR)
    # In tree: into the build's plugin folder, and installed with tracer.
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TRACER_PLUGIN_OUTPUT_DIR})
    install(TARGETS ${target} LIBRARY DESTINATION ${TRACER_INSTALL_PLUGIN_DIR})
    # Installed, a plugin finds the tracer libraries it links (libtracer_core,
    # the nmpc's clock library, ...) in <prefix>/lib from its own folder
    # <prefix>/lib/tracer/plugins, not in <prefix>/lib/tracer/lib.
    file(RELATIVE_PATH _to_lib "/${TRACER_INSTALL_PLUGIN_DIR}" "/${CMAKE_INSTALL_LIBDIR}")
    set_target_properties(${target} PROPERTIES INSTALL_RPATH "$ORIGIN/${_to_lib}")
  endif()
  # An identifier recorded with every run that loads the plugin: in tree the
  # commit it was built from (stable across reconfigures, so configuring
  # again rebuilds nothing), out of tree the configure time. The file's
  # SHA-256, also recorded, tells builds apart exactly.
  if(DEFINED TRACER_GIT_COMMIT)
    set(_build_id "${P_NAME}-${TRACER_GIT_COMMIT}")
  else()
    string(TIMESTAMP _build_time "%Y%m%dT%H%M%SZ" UTC)
    set(_build_id "${P_NAME}-${_build_time}")
  endif()
  target_compile_definitions(${target} PRIVATE TRACER_PLUGIN_BUILD_ID="${_build_id}")
  # Every plugin of the tree, for the `tracer_main` target (what the main
  # job needs: the command, the plugins, their libraries).
  set_property(GLOBAL APPEND PROPERTY TRACER_PLUGIN_TARGETS ${target})
endfunction()
