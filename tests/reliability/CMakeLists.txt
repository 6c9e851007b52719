# Storage faults through the `tracer` command (docs/reliability.md).
tracer_add_test(storage_faults_test SOURCES storage_faults_test.cc LIBS tracer_store SQLite::SQLite3)
add_dependencies(storage_faults_test tracer tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant
  tracer_plugin_joint_pd)
