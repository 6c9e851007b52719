tracer_add_plugin(NAME policy SOURCES policy.cc LIBS tracer_learning)
