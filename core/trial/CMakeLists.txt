add_library(tracer_trial STATIC metrics.cc episode.cc worker_pool.cc trial.cc)
add_library(tracer::trial ALIAS tracer_trial)
target_link_libraries(tracer_trial
  PUBLIC tracer_records tracer_core tracer_model tracer_plugin tracer_sim nlohmann_json::nlohmann_json)
