add_library(tracer_experiment STATIC json_params.cc spec.cc)
add_library(tracer::experiment ALIAS tracer_experiment)
target_link_libraries(tracer_experiment PUBLIC tracer_core tracer_model tracer_plugin nlohmann_json::nlohmann_json)
