# Loads every plugin in the build and runs it briefly, so a new plugin is
# covered on the day it is added.
tracer_add_test(plugin_smoke_test SOURCES plugin_smoke_test.cc LIBS tracer_plugin tracer_model tracer_experiment)
