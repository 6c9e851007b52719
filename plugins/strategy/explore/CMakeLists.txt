tracer_add_plugin(NAME explore SOURCES explore.cc)
