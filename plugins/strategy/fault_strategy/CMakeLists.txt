tracer_add_plugin(NAME fault_strategy SOURCES fault_strategy.cc LIBS tracer_learning)
