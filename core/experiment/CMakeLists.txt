add_library(tracer_experiment STATIC spec.cc context_generator.cc runner.cc fixed_baseline.cc steered_baseline.cc)
add_library(tracer::experiment ALIAS tracer_experiment)
target_link_libraries(tracer_experiment
  PUBLIC tracer_trial tracer_store nlohmann_json::nlohmann_json PRIVATE fmt::fmt)
target_compile_definitions(tracer_experiment PRIVATE
  TRACER_VERSION="${PROJECT_VERSION}" TRACER_GIT_COMMIT="${TRACER_GIT_COMMIT}"
  TRACER_INSTALL_ROBOT_DIR="${TRACER_INSTALL_ROBOT_DIR}" TRACER_SOURCE_ROBOT_DIR="${PROJECT_SOURCE_DIR}/experiments/robots")
