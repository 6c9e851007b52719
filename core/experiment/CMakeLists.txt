add_library(tracer_experiment STATIC json_params.cc spec.cc metrics.cc episode.cc record_codec.cc runner.cc)
add_library(tracer::experiment ALIAS tracer_experiment)
target_link_libraries(tracer_experiment
  PUBLIC tracer_core tracer_model tracer_plugin tracer_store tracer_sim nlohmann_json::nlohmann_json)
target_compile_definitions(tracer_experiment PRIVATE
  TRACER_VERSION="${PROJECT_VERSION}" TRACER_GIT_COMMIT="${TRACER_GIT_COMMIT}")
