# tracer_core: common + layers, one shared library that the host and every
# plugin link, so each interface has exactly one vtable and typeinfo.
add_library(tracer_core SHARED
  check.cc
  error.cc
  sha256.cc
  param_list.cc
  json_params.cc
  json_file.cc
  input_file.cc
  output_file.cc
  range_checker.cc
  search_path.cc
  ../layers/layer.cc
  ../layers/messages.cc
  ../layers/theta.cc)
add_library(tracer::core ALIAS tracer_core)
target_include_directories(tracer_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/tracer>)
target_link_libraries(tracer_core PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
set_target_properties(tracer_core PROPERTIES EXPORT_NAME core)
