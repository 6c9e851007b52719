# The episode records are their own small library so that the store can map
# them to rows without linking the simulator.
add_library(tracer_records STATIC records.cc)
target_link_libraries(tracer_records PUBLIC tracer_core PRIVATE nlohmann_json::nlohmann_json)

add_library(tracer_trial STATIC record_codec.cc metrics.cc episode.cc worker_pool.cc trial.cc)
add_library(tracer::trial ALIAS tracer_trial)
target_link_libraries(tracer_trial
  PUBLIC tracer_records tracer_core tracer_model tracer_plugin tracer_sim nlohmann_json::nlohmann_json)
