# Loads every plugin in the build and runs it briefly, so a new plugin is
# covered on the day it is added.
tracer_add_test(plugin_smoke_test SOURCES plugin_smoke_test.cc LIBS tracer_plugin tracer_model tracer_experiment)
add_dependencies(plugin_smoke_test tracer_plugin_anchor tracer_plugin_none tracer_plugin_constant tracer_plugin_joint_pd tracer_plugin_policy tracer_plugin_identity tracer_plugin_calibrated tracer_plugin_nmpc
  tracer tracer-bench-nmpc)
