# Loads every plugin in the build and runs it briefly, so a new plugin is
# covered on the day it is added.
tracer_add_test(plugin_smoke_test SOURCES plugin_smoke_test.cc fault_plugins_test.cc LIBS tracer_plugin tracer_model tracer_experiment tracer_store tracer_interaction)
get_property(_plugins GLOBAL PROPERTY TRACER_PLUGIN_TARGETS)
add_dependencies(plugin_smoke_test ${_plugins} tracer tracer-bench-nmpc)
