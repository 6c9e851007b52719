add_executable(tracer main.cc cli_input.cc cmd_plugins.cc cmd_validate.cc cmd_db.cc cmd_run.cc cmd_bench.cc cmd_report.cc cmd_train.cc cmd_baseline.cc cmd_merge.cc cmd_submit.cc cmd_fit.cc)
target_link_libraries(tracer PRIVATE tracer_submit tracer_interaction_fit tracer_calibration_fit tracer_training tracer_experiment tracer_analysis tracer_replay_episode tracer_store tracer_plugin tracer_sim CLI11::CLI11 fmt::fmt)
target_compile_definitions(tracer PRIVATE TRACER_VERSION="${PROJECT_VERSION}" TRACER_GIT_COMMIT="${TRACER_GIT_COMMIT}")
install(TARGETS tracer RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
