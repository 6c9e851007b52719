tracer_add_plugin(NAME none SOURCES none.cc)
