tracer_add_plugin(NAME no_history SOURCES no_history.cc LIBS tracer_interaction)
