tracer_add_plugin(NAME fault_objective SOURCES fault_objective.cc)
