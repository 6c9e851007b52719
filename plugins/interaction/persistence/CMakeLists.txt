tracer_add_plugin(NAME persistence SOURCES persistence.cc LIBS tracer_interaction)
