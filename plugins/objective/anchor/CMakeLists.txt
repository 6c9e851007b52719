tracer_add_plugin(NAME anchor SOURCES anchor.cc)
