# tracer_calibration: Ω_η, the context descriptor φ(c) and the regret model
# of the calibrated Objective (its file format), linked by the `calibrated`
# plugin.
add_library(tracer_calibration STATIC outcome.cc context_descriptor.cc regret_model.cc)
add_library(tracer::calibration ALIAS tracer_calibration)
target_link_libraries(tracer_calibration PUBLIC tracer_core tracer_model Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)

# Fitting it from stored calibration sweeps (`tracer fit objective`): reads
# databases, so it sits above the store; kept apart so the plugin links no
# SQLite.
add_library(tracer_calibration_fit STATIC fit.cc)
target_link_libraries(tracer_calibration_fit PUBLIC tracer_calibration tracer_store tracer_fit_spec PRIVATE fmt::fmt)
