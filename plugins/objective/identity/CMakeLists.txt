tracer_add_plugin(NAME identity SOURCES identity.cc)
