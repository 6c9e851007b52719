# tracer_interaction: the Interaction model (encoder + response predictor,
# its file format), linked by the `history` and `no_history` plugins.
add_library(tracer_interaction STATIC response_model.cc)
add_library(tracer::interaction ALIAS tracer_interaction)
target_link_libraries(tracer_interaction PUBLIC tracer_core Eigen3::Eigen nlohmann_json::nlohmann_json)

# Fitting it from stored sweeps (`tracer fit interaction`): reads databases,
# so it sits above the store; kept apart so the plugins link no SQLite.
add_library(tracer_interaction_fit STATIC dataset.cc fit.cc)
target_link_libraries(tracer_interaction_fit PUBLIC tracer_interaction tracer_store tracer_records tracer_fit_spec tracer_model
  PRIVATE fmt::fmt)
