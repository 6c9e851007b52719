add_library(tracer_plugin STATIC registry.cc)
add_library(tracer::plugin ALIAS tracer_plugin)
target_link_libraries(tracer_plugin PUBLIC tracer_core PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(tracer_plugin PRIVATE
  TRACER_BUILD_PLUGIN_DIR="${TRACER_PLUGIN_OUTPUT_DIR}"
  TRACER_INSTALL_PLUGIN_DIR="${TRACER_INSTALL_PLUGIN_DIR}")
