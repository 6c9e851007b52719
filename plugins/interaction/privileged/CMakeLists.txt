tracer_add_plugin(NAME privileged SOURCES privileged.cc LIBS tracer_interaction)
