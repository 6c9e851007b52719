tracer_add_plugin(NAME history SOURCES history.cc LIBS tracer_interaction)
