tracer_add_plugin(NAME constant SOURCES constant.cc)
