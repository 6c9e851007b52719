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
  endif()
  # A per-build identifier recorded with every run that loads the plugin.
  string(TIMESTAMP _build_time "%Y%m%dT%H%M%SZ" UTC)
  target_compile_definitions(${target} PRIVATE TRACER_PLUGIN_BUILD_ID="${P_NAME}-${_build_time}")
endfunction()
