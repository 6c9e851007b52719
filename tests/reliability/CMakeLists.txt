# Storage faults through the `tracer` command (docs/reliability.md).
tracer_add_test(storage_faults_test SOURCES storage_faults_test.cc LIBS tracer_store SQLite::SQLite3)
add_dependencies(storage_faults_test tracer tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_joint_pd)
# The hostile-input catalogue of the commands (replay, fits, model files,
# robot lookup), through the `tracer` command.
tracer_add_test(hostile_input_test SOURCES hostile_input_test.cc LIBS tracer_core SQLite::SQLite3)
add_dependencies(hostile_input_test tracer tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_joint_pd tracer_plugin_history tracer_plugin_calibrated fixture_faulty_strategy fixture_signal_strategy)
